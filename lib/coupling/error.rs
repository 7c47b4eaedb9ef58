//! Errors of the coupling step: each names the step, the particle or cell, and the quantity.

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum CouplingError {
    /// A model name in the scene that is not known; lists the valid ones.
    #[error(transparent)]
    UnknownName(#[from] crate::registry::UnknownName),
    /// An input array has the wrong length.
    #[error("{step}: array `{array}` has length {got}, expected {expected}")]
    Length {
        step: &'static str,
        array: &'static str,
        got: usize,
        expected: usize,
    },
    /// A particle whose x-z footprint covers more cells than the fixed stencil holds.
    #[error(
        "void fraction: particle {particle} (radius {radius_m} m) spans {cells} cells along {axis}; \
         the stencil holds 3 — the grid is finer than the particle radius there"
    )]
    StencilTooSmall {
        particle: usize,
        radius_m: f64,
        cells: usize,
        axis: &'static str,
    },
    /// A non-finite or out-of-range value.
    #[error("{step}: {quantity} = {value} is not finite/valid at {location}")]
    NonFinite {
        step: &'static str,
        quantity: &'static str,
        value: f64,
        location: String,
    },
    /// A parameter outside its valid range.
    #[error("{what}: {message}")]
    BadParameter { what: &'static str, message: String },
}

/// Check the length of an input slice.
pub(crate) fn check_len(
    step: &'static str,
    array: &'static str,
    got: usize,
    expected: usize,
) -> Result<(), CouplingError> {
    if got == expected {
        Ok(())
    } else {
        Err(CouplingError::Length {
            step,
            array,
            got,
            expected,
        })
    }
}
