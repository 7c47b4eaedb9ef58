//! Contact laws (Sect. 2.4, docs/design.md §3 "DEM contact"). A law is a type behind [`ContactLaw`]; the
//! world picks one by name once and runs a monomorphised force kernel for it.
//!
//! Conventions for one contact between particle i and a partner j (a particle or a wall):
//! `n` is the unit normal pointing from j to i, the overlap is `delta > 0`, and `v_rel` is the
//! velocity of i's surface relative to j's surface at the contact point,
//! `v_rel = v_i - v_j - (r_i w_i + r_j w_j) x n`. The force returned acts on i; j gets its negative.

mod cohesion;
mod epsd;
mod hertz_mindlin;
mod jkr;
mod rolling;

pub use cohesion::{CohesionArea, CohesionLaw, LinearCohesion, NoCohesion};
pub use epsd::EpsdRolling;
pub use hertz_mindlin::{FrictionNormalForce, HertzMindlin};
pub use jkr::{jkr_attraction, jkr_contact, JkrCohesion};
pub use rolling::{CdtRolling, NoRolling, RollingInput, RollingLaw, RollingOutput};

use super::material::PairParams;
use super::vec3::V3;

/// Kinematics of one contact, built by the force kernel.
#[derive(Clone, Copy, Debug)]
pub struct ContactInput {
    /// Unit normal from partner j to particle i.
    pub n: V3,
    /// Normal overlap [m], > 0.
    pub delta: f64,
    /// Relative surface velocity of i w.r.t. j at the contact point [m/s].
    pub v_rel: V3,
    /// Relative angular velocity w_i - w_j [rad/s] (w_j = 0 for a wall).
    pub w_rel: V3,
    /// Radius of i [m] (torque arm).
    pub r_i: f64,
    /// Radius of j [m] (torque arm; 0 for a wall, which takes no torque).
    pub r_j: f64,
    /// Effective radius R* [m] (r_i for a wall).
    pub r_star: f64,
    /// Effective mass m* [kg] (m_i for a wall).
    pub m_star: f64,
    /// Inverse moments of inertia [1/(kg m^2)] (0 for a wall), for the rolling chatter guard.
    pub inv_inertia_i: f64,
    pub inv_inertia_j: f64,
    /// Time step [s].
    pub dt: f64,
}

/// Force and torques from one contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactOutput {
    /// Force on i [N]; j receives `-force_i`.
    pub force_i: V3,
    /// Torque on i [N m].
    pub torque_i: V3,
    /// Torque on j [N m].
    pub torque_j: V3,
    /// The contact's dashpots for the point-implicit damping (`dem::implicit`): [normal,
    /// tangential] [kg/s] and the rolling law's rotational dashpot [on i, on j] [N m s]; zero
    /// where none acts (a clipped normal force, a slipping contact, no rolling friction).
    pub damping: [f64; 4],
}

/// The state a contact carries from step to step, stored with i as the pair's first particle
/// (swapping the pair negates both parts).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactHistory {
    /// Tangential spring displacement of i relative to j [m].
    pub tangential: V3,
    /// Rolling spring force h of i [N], its torque R_i h (`epsd.rs`; zero for laws without one).
    pub rolling: V3,
}

impl ContactHistory {
    /// The same history seen from the other particle.
    pub fn reversed(self) -> Self {
        let neg = |v: V3| [-v[0], -v[1], -v[2]];
        ContactHistory {
            tangential: neg(self.tangential),
            rolling: neg(self.rolling),
        }
    }
}

/// A contact force law with a per-contact history.
pub trait ContactLaw: Sync + Send {
    /// Evaluate the contact and update its history (the tangential spring displacement, rotated
    /// into the current tangent plane and rescaled on Coulomb slip; the rolling spring).
    fn evaluate(
        &self,
        c: &ContactInput,
        p: &PairParams,
        history: &mut ContactHistory,
    ) -> ContactOutput;
}

/// A kernel generic over the cohesion law, run with the law a [`CohesionKind`] names
/// ([`CohesionKind::with_law`]): the dispatch happens once, the kernel is monomorphised.
pub trait WithCohesionLaw {
    type Out;
    fn run<C: CohesionLaw>(self, law: C) -> Self::Out;
}

/// The cohesion-law table: a line per law gives its variant, the law made from the contact
/// spec (its parameters), the names it is registered under and its one-line doc. The enum, the
/// name registry and the dispatch ([`CohesionKind::with_law`]) are made from it, so a new law
/// is its file plus one line of the table.
macro_rules! cohesion_laws {
    ($( $( #[doc = $doc:literal] )+ $variant:ident = |$spec:ident| $make:expr, [$($name:literal),+] );+ $(;)?) => {
        /// Cohesion model by name (`[dem] cohesion`).
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum CohesionKind {
            $( $( #[doc = $doc] )+ $variant, )+
        }

        crate::registry!(CohesionKind, "cohesion model", [
            $( $( $name => CohesionKind::$variant ),+ ),+
        ]);

        impl CohesionKind {
            /// Run `kernel` with this kind's law, its parameters taken from `spec`.
            #[inline]
            pub fn with_law<K: WithCohesionLaw>(self, spec: &ContactModelSpec, kernel: K) -> K::Out {
                match self {
                    $( CohesionKind::$variant => {
                        let $spec = spec;
                        kernel.run($make)
                    } )+
                }
            }
        }
    };
}

cohesion_laws! {
    /// F = K A, Eq. (23), through `[dem] cohesion_area` (`cohesion.rs`).
    LinearArea = |spec| LinearCohesion { area: spec.cohesion_area }, ["linear_area"];
    /// Johnson-Kendall-Roberts with the pairs' surface energy gamma (`jkr.rs`).
    Jkr = |_spec| JkrCohesion, ["jkr"];
    /// No attraction.
    None = |_spec| NoCohesion, ["none"];
}

/// Rolling-friction model names: "cdt" (constant directional torque), "epsd"
/// (elastic-plastic spring-dashpot) or "none".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RollingKind {
    /// Constant directional torque (`rolling.rs`).
    Cdt,
    /// Elastic-plastic spring-dashpot (`epsd.rs`).
    Epsd,
    /// No rolling resistance.
    None,
}

crate::registry!(RollingKind, "rolling-friction model", [
    "cdt" => RollingKind::Cdt,
    "epsd" => RollingKind::Epsd,
    "none" => RollingKind::None,
]);

/// The contact model selection, plain data for the scene parser.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactModelSpec {
    /// Only "hertz_mindlin" exists; kept as a slot so other normal/tangential laws can be added.
    pub normal: NormalKind,
    pub cohesion: CohesionKind,
    pub rolling: RollingKind,
    /// Clip a negative (attractive) elastic + damping normal force to zero (LIGGGHTS
    /// `limitForce on`). Default false: the realised restitution then equals the input.
    pub clip_attractive: bool,
    /// The normal force of the Coulomb and rolling caps (see `hertz_mindlin`).
    pub friction_normal_force: FrictionNormalForce,
    /// The area of the linear cohesion (see `cohesion`).
    pub cohesion_area: CohesionArea,
}

impl Default for ContactModelSpec {
    /// The paper's model, Hertz-Mindlin with linear cohesion under the contact-force cap of
    /// Eq. (17), with elastic-plastic rolling resistance (`epsd.rs` says why not the paper's
    /// constant directional torque).
    fn default() -> Self {
        ContactModelSpec {
            normal: NormalKind::HertzMindlin,
            cohesion: CohesionKind::LinearArea,
            rolling: RollingKind::Epsd,
            clip_attractive: false,
            friction_normal_force: FrictionNormalForce::default(),
            cohesion_area: CohesionArea::default(),
        }
    }
}

impl ContactModelSpec {
    /// The selection from the scene's names; the two caps' and the area's default when absent.
    pub fn from_names(
        normal: &str,
        cohesion: &str,
        rolling: &str,
        clip_attractive: bool,
    ) -> Result<Self, String> {
        Ok(ContactModelSpec {
            normal: NormalKind::from_name(normal).map_err(|e| e.to_string())?,
            cohesion: CohesionKind::from_name(cohesion).map_err(|e| e.to_string())?,
            rolling: RollingKind::from_name(rolling).map_err(|e| e.to_string())?,
            clip_attractive,
            ..Default::default()
        })
    }

    /// The same selection with the cap's normal force and the cohesive area named.
    pub fn with_cohesion_reading(
        self,
        friction_normal_force: &str,
        cohesion_area: &str,
    ) -> Result<Self, String> {
        Ok(ContactModelSpec {
            friction_normal_force: FrictionNormalForce::from_name(friction_normal_force)?,
            cohesion_area: CohesionArea::from_name(cohesion_area)?,
            ..self
        })
    }
}

/// Normal/tangential law names: "hertz_mindlin".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalKind {
    HertzMindlin,
}

crate::registry!(NormalKind, "contact model", [
    "hertz_mindlin" => NormalKind::HertzMindlin,
]);
