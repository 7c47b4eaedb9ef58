//! Turbulence modulation by the grains: what the drag does to k and epsilon.
//!
//! Formula (`drag_sink`): in the two-fluid k-epsilon equations the interphase drag adds
//! S_k = (beta / rho_F) (k_FP - 2 k) to the k equation, k_FP the covariance of the air's and the
//! grains' velocity fluctuations (Elghobashi & Abou-Arab 1983, Phys. Fluids 26, 931-938). Grains
//! that do not follow the air's eddies, as in a bed at rest, or heavy grains in saltation whose
//! relaxation time m / beta is long against an eddy's, have k_FP ~ 0, so
//!     S_k = -(2 beta / rho_F) k,    S_eps = -C_e3 (2 beta / rho_F) eps,
//! with C_e3 = 1 by default: the sink takes k and epsilon at one rate and leaves the eddies'
//! time scale k / epsilon (and omega) as it was (Chen & Wood 1985, Can. J. Chem. Eng. 63,
//! 349-360, use 1.2). Both enter implicitly, as a diagonal term, so k and epsilon stay positive.
//! beta [kg/(m^3 s)] is the cell's drag coefficient per unit volume: the mean of the implicit
//! momentum-source coefficients on its four faces (`MomentumSource::u_beta`, `w_beta`), which the
//! coupling fills each CFD step. In a settled bed the sink rate is an order above the bed's own
//! eps / k (the figures: `validation/turbulence-sink/README.md`).
//!
//! Defaults: `none` (the paper models no modulation). Restrictions: the sink needs the drag's
//! implicit coefficient, so it acts only with a secant or Newton linearisation (the coupled
//! run's default, secant); the cell's beta is the mean over its four faces, so a cell on a wall
//! or the domain's edge (whose wall face carries none) gets up to an eighth less, and a clear
//! cell above the bed gets about an eighth of the bed's rate through their shared face; it neglects the production by the grains' wakes, which matters
//! only where the pore Reynolds number |u| d / nu exceeds about 100 (Nakayama & Kuwahara 1999,
//! J. Fluids Eng. 121, 427-433), not in a snow bed.

/// How one modulation law turns a cell's drag coefficient into implicit sink rates [1/s].
pub trait ModulationLaw {
    /// (k, epsilon) sink rates [1/s] for a cell with drag coefficient `beta` [kg/(m^3 s)] in air
    /// of density `rho` [kg/m^3].
    fn rates(&self, beta: f64, rho: f64) -> (f64, f64);
}

/// No modulation: the grains act on the air's momentum only (the paper's model).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NoModulation;

impl ModulationLaw for NoModulation {
    fn rates(&self, _beta: f64, _rho: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}

/// The drag-induced sink of k and epsilon (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DragSink {
    /// Epsilon's sink over k's [-]. Default 1.
    pub c_e3: f64,
}

impl Default for DragSink {
    fn default() -> Self {
        DragSink { c_e3: 1.0 }
    }
}

impl ModulationLaw for DragSink {
    fn rates(&self, beta: f64, rho: f64) -> (f64, f64) {
        let s = 2.0 * beta.max(0.0) / rho;
        (s, self.c_e3 * s)
    }
}

/// A modulation law selected by name (`[couple] turbulence_modulation`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TurbulenceModulation {
    NoModulation(NoModulation),
    DragSink(DragSink),
}

crate::registry!(TurbulenceModulation, "turbulence modulation", [
    "none" => TurbulenceModulation::NoModulation(NoModulation),
    "drag_sink" => TurbulenceModulation::DragSink(DragSink::default()),
]);

impl Default for TurbulenceModulation {
    fn default() -> Self {
        TurbulenceModulation::NoModulation(NoModulation)
    }
}

impl TurbulenceModulation {
    /// Whether the law adds anything (the solver skips the per-cell work otherwise).
    pub fn is_none(&self) -> bool {
        matches!(self, TurbulenceModulation::NoModulation(_))
    }
}

impl ModulationLaw for TurbulenceModulation {
    fn rates(&self, beta: f64, rho: f64) -> (f64, f64) {
        match self {
            TurbulenceModulation::NoModulation(m) => m.rates(beta, rho),
            TurbulenceModulation::DragSink(m) => m.rates(beta, rho),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drag_sink_rates_are_twice_beta_over_rho() {
        let (k, e) = DragSink::default().rates(800.0, 1.225);
        assert!((k - 2.0 * 800.0 / 1.225).abs() < 1e-9, "{k}");
        assert_eq!(k, e);
        let (k, e) = DragSink { c_e3: 1.2 }.rates(10.0, 1.0);
        assert!(
            (k - 20.0).abs() < 1e-12 && (e - 24.0).abs() < 1e-12,
            "{k} {e}"
        );
        assert_eq!(NoModulation.rates(800.0, 1.225), (0.0, 0.0));
        // a negative coefficient (none is made, but the clip is the law's) adds no source
        assert_eq!(DragSink::default().rates(-5.0, 1.0), (0.0, 0.0));
    }

    #[test]
    fn names_round_trip() {
        for n in TurbulenceModulation::NAMES {
            assert_eq!(TurbulenceModulation::from_name(n).unwrap().name(), *n);
        }
        assert!(TurbulenceModulation::from_name("sink").is_err());
    }
}
