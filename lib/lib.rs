//! snowdrift: a CFD-DEM simulator of wind-driven snow drift on stepped flat roofs.
//!
//! The library is split by physics; each module owns its state and exposes a small API.
//! The stage executables in `bins/` are thin wrappers over it. Equation numbers `Eq. (n)` refer
//! to Zhao et al. (2016), "CFD-DEM modeling of snowdrifts on stepped flat roofs", Wind and
//! Structures 23(6); `docs/design.md §n` to the project's design notes where the paper is ambiguous.

pub mod calibration;
pub mod cfd;
pub mod checkpoint;
pub mod cli;
pub mod coupling;
pub mod dem;
pub mod diagnostics;
pub mod mesh;
pub mod pareto;
pub mod profile;
pub mod registry;
pub mod report;
pub mod scene;
pub mod stages;
pub mod textfile;
pub mod validation;
