//! Turbulence closures behind one table, chosen by name: the k-epsilon variants share the
//! k-epsilon transport (`crate::cfd::keps`) and k-omega SST has its own (`crate::cfd::sst`);
//! all use the log-law wall functions of `wall`.

mod closures;
pub mod modulation;
pub mod sst;
pub mod wall;
pub mod wall_distance;

pub use closures::{KEpsClosure, KatoLaunder, RealizableKe, StandardKe, VelocityGradient};
pub use modulation::{ModulationLaw, TurbulenceModulation};
pub use sst::KOmegaSst;

use super::state::FlowState;

/// No model: nu_t = 0, no-slip walls resolved by the mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Laminar;

/// What a solver `S` asks of a turbulence model: one transport step of its equations and the
/// eddy viscosity from them. Each model's kernel is generic, so the inner loops are
/// monomorphised; [`Turbulence`] dispatches once per call. The impls live beside the kernels
/// (`cfd::keps` for every [`KEpsClosure`], `cfd::sst`, `cfd::solver` for [`Laminar`]), so this
/// module does not depend on the solver.
pub(crate) trait TurbulenceModel<S>: Copy {
    /// Advance the model's transport equations; the scaled residuals of k and of its second
    /// variable (epsilon or omega).
    fn transport(&self, sv: &mut S, s: &mut FlowState, dt: Option<f64>) -> (f64, f64);
    /// nu_t [m^2/s] into `s.nu_t`.
    fn eddy_viscosity(&self, sv: &mut S, s: &mut FlowState);
}

/// The turbulence-model table: a line per model gives its variant (named as its type), the
/// model with its default constants, the names it is registered under and its one-line doc.
/// The enum, the name registry and the dispatch are made from it, so a new model is its file,
/// its `TurbulenceModel` impl beside its kernel and one line of the table.
macro_rules! turbulence_models {
    ($( $( #[doc = $doc:literal] )+ $variant:ident = $make:expr, [$($name:literal),+] );+ $(;)?) => {
        /// A turbulence model selected by name (`[air] turbulence`).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum Turbulence {
            $( $( #[doc = $doc] )+ $variant($variant), )+
        }

        crate::registry!(Turbulence, "turbulence model", [
            $( $( $name => Turbulence::$variant($make) ),+ ),+
        ]);

        impl Turbulence {
            pub(crate) fn transport<S>(
                &self,
                sv: &mut S,
                s: &mut FlowState,
                dt: Option<f64>,
            ) -> (f64, f64)
            where
                $( $variant: TurbulenceModel<S>, )+
            {
                match self {
                    $( Turbulence::$variant(m) => m.transport(sv, s, dt), )+
                }
            }

            pub(crate) fn eddy_viscosity<S>(&self, sv: &mut S, s: &mut FlowState)
            where
                $( $variant: TurbulenceModel<S>, )+
            {
                match self {
                    $( Turbulence::$variant(m) => m.eddy_viscosity(sv, s), )+
                }
            }
        }
    };
}

turbulence_models! {
    /// Shih et al. (1995) realizable k-epsilon, the paper's model (Table 2).
    RealizableKe = RealizableKe::default(), ["realizable_ke"];
    /// Launder & Spalding (1974) standard k-epsilon.
    StandardKe = StandardKe::default(), ["standard_ke"];
    /// Standard k-epsilon with the Kato & Launder (1993) production P = nu_t S Omega.
    KatoLaunder = KatoLaunder::default(), ["kato_launder"];
    /// Menter (1994, 2003) k-omega SST with the log-law wall functions.
    KOmegaSst = KOmegaSst::default(), ["k_omega_sst"];
    /// No model: nu_t = 0, no-slip walls resolved by the mesh.
    Laminar = Laminar, ["laminar", "none"];
}

impl Turbulence {
    pub fn is_laminar(&self) -> bool {
        matches!(self, Turbulence::Laminar(_))
    }
}
