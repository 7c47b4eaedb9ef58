//! Turbulence closures behind one trait, chosen by name; the k-epsilon transport and the
//! log-law wall functions are shared by the three k-epsilon variants.

mod closures;
pub mod wall;

pub use closures::{KEpsClosure, KatoLaunder, RealizableKe, StandardKe, VelocityGradient};

/// A turbulence model selected by name. The k-epsilon variants dispatch once per call into the
/// generic transport kernel (`crate::cfd::solver`), so the inner loops are monomorphised.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Turbulence {
    /// No model: nu_t = 0, no-slip walls resolved by the mesh.
    Laminar,
    /// Shih et al. (1995) realizable k-epsilon.
    RealizableKe(RealizableKe),
    /// Launder & Spalding (1974) standard k-epsilon.
    StandardKe(StandardKe),
    /// Standard k-epsilon with the Kato & Launder (1993) production P = nu_t S Omega.
    KatoLaunder(KatoLaunder),
}

crate::registry!(Turbulence, "turbulence model", [
    "realizable_ke" => Turbulence::RealizableKe(RealizableKe::default()),
    "standard_ke" => Turbulence::StandardKe(StandardKe::default()),
    "kato_launder" => Turbulence::KatoLaunder(KatoLaunder::default()),
    "laminar" => Turbulence::Laminar,
    "none" => Turbulence::Laminar,
]);

impl Turbulence {
    pub fn is_laminar(&self) -> bool {
        matches!(self, Turbulence::Laminar)
    }
}
