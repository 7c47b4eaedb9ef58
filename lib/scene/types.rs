//! The scene file: every key, its SI unit, and the reason for its default.
//!
//! Unknown keys are refused (`deny_unknown_fields`) so that a misspelt key never silently falls
//! back to a default. Geometry has no defaults: a scene must say what building it is.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub scene: Meta,
    pub geometry: Geometry,
    #[serde(default)]
    pub mesh: MeshParams,
    #[serde(default)]
    pub materials: Materials,
    #[serde(default)]
    pub particles: Particles,
    #[serde(default)]
    pub air: Air,
    #[serde(default)]
    pub inlet: Inlet,
    #[serde(default)]
    pub dem: Dem,
    #[serde(default)]
    pub settle: Settle,
    #[serde(default)]
    pub couple: Couple,
    #[serde(default)]
    pub profile: Profile,
    /// The folder relative paths in the scene resolve against: the scene file's. Not a key and
    /// not part of the fingerprint, so a scene means the same wherever it lies.
    #[serde(skip)]
    pub folder: std::path::PathBuf,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Meta {
    /// Short identifier, written into every checkpoint so that files of different scenes are told apart.
    pub name: String,
    #[serde(default)]
    pub description: String,
}

/// The building in the x-z plane (x downwind from the inlet, z up from the ground) and the
/// domain around it. The building is either `[[geometry.block]]` entries or the stepped flat roof
/// of docs/design.md §3 in five keys (lower roof windward, higher roof right behind it), which
/// expand to two blocks (lib/scene/building.rs); a scene gives one or the other. All lengths in
/// metres.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// Domain length along the wind [m] (paper Sect. 4.2: 31 m).
    pub domain_length_m: f64,
    /// Domain height [m] (paper Sect. 4.2: 10 m).
    pub domain_height_m: f64,
    /// Stepped roof: distance from the inlet to the lower roof's windward wall [m]
    /// (docs/design.md §3: 8 m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower_roof_x_m: Option<f64>,
    /// Stepped roof: height of the lower roof H [m] (paper: H = 0.9 m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower_roof_height_m: Option<f64>,
    /// Stepped roof: length of the lower roof along the wind [m] (docs/design.md §3: 3H).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower_roof_length_m: Option<f64>,
    /// Stepped roof: height of the higher roof [m] (docs/design.md §3: 2H, a step of H).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub higher_roof_height_m: Option<f64>,
    /// Stepped roof: length of the higher roof along the wind [m] (docs/design.md §3: 2H).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub higher_roof_length_m: Option<f64>,
    /// Spanwise width W of the periodic DEM slab [m]; CFD cell volume is dx*dz*W. Default 11 mm:
    /// 2.7 m x 0.1 m x 11 mm at solid fraction 0.6 holds about Table 3's n0 = 126,920 particles.
    #[serde(default = "d::span_m")]
    pub span_m: f64,
    /// The building as a union of blocks, `[[geometry.block]]` (instead of the stepped-roof
    /// keys). The first snow-covered roof is the drift roof: its height is H and its windward
    /// edge x/H = 0 for the profile, the air lines and the calibration.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub block: Vec<BlockSpec>,
}

/// One block of the building, `[[geometry.block]]`: [x0_m, x1_m] along the wind and
/// [base_m, height_m] up from the ground.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BlockSpec {
    /// Windward face [m from the inlet].
    pub x0_m: f64,
    /// Leeward face [m from the inlet].
    pub x1_m: f64,
    /// Top [m above the ground].
    pub height_m: f64,
    /// Underside [m above the ground]: 0 for a block on the ground, above it for a canopy or an
    /// overhang (air passes below).
    #[serde(default)]
    pub base_m: f64,
    /// The block's exposed top carries the initial bed.
    #[serde(default)]
    pub snow: bool,
    /// Initial bed depth on this block [m] (default settle.initial_depth_m); only with snow = true.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub snow_depth_m: Option<f64>,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeshParams {
    /// Smallest cell at the ground and the building walls [m]. Default 0.01 m, the paper's Sect. 4.2.
    #[serde(default = "d::min_cell_m")]
    pub min_cell_m: f64,
    /// Target ratio of adjacent cell sizes away from walls [-]. Default 1.15, below the 1.2 that
    /// keeps second-order accuracy of the stretched-grid stencils; the generator never exceeds 1.2.
    #[serde(default = "d::growth_ratio")]
    pub growth_ratio: f64,
    /// Largest cell anywhere [m]. Default 0.5 m: 1/20 of the domain height, far from the building.
    #[serde(default = "d::max_cell_m")]
    pub max_cell_m: f64,
    /// Largest streamwise cell over the building [m]. Default 0.05 m: about 54 cells along the lower
    /// roof, fine enough to resolve the drift profile the paper plots at x/H steps of 0.1-0.2.
    #[serde(default = "d::roof_max_cell_m")]
    pub roof_max_cell_m: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Materials {
    /// Material library: a built-in one by name (`zhao2016`: the paper's Table 1, the default) or
    /// a TOML file, relative to the scene file's folder.
    #[serde(default = "d::materials_file")]
    pub file: String,
    /// Material of the particles, by name in the library.
    #[serde(default = "d::particle_material")]
    pub particle: String,
    /// Material of the ground and the building walls, by name in the library (paper: concrete).
    #[serde(default = "d::wall_material")]
    pub wall: String,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Particles {
    /// Mean particle diameter [m]. Default 3 mm (paper Sect. 3.1).
    #[serde(default = "d::diameter_mean_m")]
    pub diameter_mean_m: f64,
    /// Standard deviation of the diameter [m]. Default 0.05 mm (paper Sect. 3.1, "0.05").
    #[serde(default = "d::diameter_std_m")]
    pub diameter_std_m: f64,
    /// Truncation of the normal distribution in standard deviations [-]. Default 3 (docs/design.md §3).
    #[serde(default = "d::truncation_sigma")]
    pub truncation_sigma: f64,
    /// Seed of every random stream of the run (insertion, diameters, dispersion).
    #[serde(default = "d::seed")]
    pub seed: u64,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Air {
    /// Air density [kg/m^3]. Default 1.225, ISA sea level (docs/design.md §3).
    #[serde(default = "d::air_density")]
    pub density_kg_m3: f64,
    /// Dynamic viscosity [Pa s]. Default 1.79e-5 (docs/design.md §3).
    #[serde(default = "d::air_viscosity")]
    pub viscosity_pa_s: f64,
    /// Turbulence model by name. Default realizable k-epsilon, the paper's Table 2.
    #[serde(default = "d::turbulence")]
    pub turbulence: String,
    /// Gravitational acceleration [m/s^2], acting in -z.
    #[serde(default = "d::gravity")]
    pub gravity_m_s2: f64,
}

/// Velocity inlet, Table 2: u = v_b (z/z_b)^alpha, turbulence from I_u(z).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Inlet {
    /// v_b, the reference wind speed [m/s]. Default 24 m/s (Table 3, Case 1).
    #[serde(default = "d::reference_speed")]
    pub reference_speed_m_s: f64,
    /// z_b, the reference height [m]. Default 10 m, the meteorological convention; the paper does
    /// not state it (docs/design.md §3).
    #[serde(default = "d::reference_height")]
    pub reference_height_m: f64,
    /// alpha, the power-law exponent [-]. Default 0.16 (Davenport 1965, Table 2).
    #[serde(default = "d::power_law_exponent")]
    pub power_law_exponent: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Dem {
    /// Time step as a fraction of the Rayleigh step [-]. Absent: the stage chooses the largest step
    /// that the cohesive contact law keeps stable (docs/design.md §3, "Time step").
    #[serde(default)]
    pub dt_fraction: Option<f64>,
    /// Contact law by name. Default Hertz-Mindlin with restitution damping (docs/design.md §3).
    #[serde(default = "d::contact")]
    pub contact: String,
    /// Cohesion model by name: "linear_area" (default: F = K A, Eq. (23)), "jkr"
    /// (Johnson-Kendall-Roberts with each interaction's `surface_energy_j_m2` from the materials
    /// file, `lib/dem/contact/jkr.rs`; not with coarse graining) or "none".
    #[serde(default = "d::cohesion")]
    pub cohesion: String,
    /// The area A of the linear cohesion F = K A, Eq. (23), by name: "hertz" (pi R* delta),
    /// "edem_linear_v1" (EDEM's original Linear Cohesion, 4 pi R* delta between grains and
    /// 2 pi R* delta at a wall) or "sjkr" (LIGGGHTS' intersection disc). Default "hertz"
    /// (`lib/dem/contact/cohesion.rs` states each). Left out of the written scene at the
    /// default, so fingerprints of older scenes are unchanged.
    #[serde(
        default = "d::cohesion_area",
        skip_serializing_if = "d::is_default_cohesion_area"
    )]
    pub cohesion_area: String,
    /// The normal force that caps the tangential force (Eq. (17)) and scales the rolling torque:
    /// "contact" (the spring-damper force of Eq. (15) before cohesion, as the paper writes and
    /// EDEM computes) or "net" (after cohesion, in absolute value, as LIGGGHTS' `tangential_reduce
    /// on`; every run before this default). Default "contact" (`lib/dem/contact/hertz_mindlin.rs`).
    /// Written into every scene, so a checkpoint of a scene from before the default changed is
    /// refused rather than continued under the other cap; to repeat such a run, add
    /// `friction_normal_force = "net"` and `rolling = "cdt"`.
    #[serde(default = "d::friction_normal_force")]
    pub friction_normal_force: String,
    /// How the integrator takes the contact dashpots: "implicit" (each particle's own velocity
    /// and spin at the end of the step, `lib/dem/implicit.rs`: the stable step is then set by
    /// the contact stiffness, 5 times the explicit one for the paper's e = 0.01) or "explicit"
    /// (at the half-step velocities, as LIGGGHTS; every run before this key). Default
    /// "implicit". Written into every scene, so a run of either kind cannot continue the other.
    /// A scene file from before this key now runs implicit at the new step: to repeat such a
    /// run exactly, add `damping = "explicit"` and `[couple] dem_steps_per_cfd_step = 50` (the
    /// explicit scheme's results are bit for bit those of the earlier builds).
    #[serde(default = "d::damping")]
    pub damping: String,
    /// Rolling-friction model by name: "epsd" (elastic-plastic spring-dashpot, Ai et al. 2011
    /// model C with EDEM's lever arms: it holds a resting grain), "cdt" (constant directional
    /// torque, EDEM type A, as the paper ran; every run before this default) or "none". Default
    /// "epsd" (`lib/dem/contact/epsd.rs` says why).
    #[serde(default = "d::rolling")]
    pub rolling: String,
    /// Clip the attractive end of the damped normal force [-]. Default false: the realised
    /// restitution then equals the input (docs/design.md §3).
    #[serde(default)]
    pub clip_attractive: bool,
    /// Verlet skin as a fraction of the mean diameter [-]. Default 0.2: rebuilds every few hundred
    /// steps at settling speeds while keeping the list short.
    #[serde(default = "d::skin_fraction")]
    pub skin_fraction: f64,
    /// DEM steps over which a grain's speed at a neighbour-list rebuild sets its own skin [-]:
    /// 2 |v| x steps x dt, at least the skin above, at most 8 times it (and within half the
    /// span). Default 32: saltating grains no longer set the rebuild rate of the resting bed.
    /// 0: one fixed skin. A cost setting: contacts are found exactly either way and the particle
    /// states keep their bits; only sums in array order (kinetic energy, the coupling's cell
    /// sums) move at round-off with the rebuild schedule. Left out of the written scene at the
    /// default, so fingerprints of older scenes are unchanged.
    #[serde(
        default = "d::skin_horizon_steps",
        skip_serializing_if = "d::is_default_skin_horizon"
    )]
    pub skin_horizon_steps: u32,
    /// Share of the grains [-] that list rebuilds may re-list one by one (only those past half
    /// their skin) before a full rebuild, which also restores the cell order the kernel's
    /// memory access relies on; each re-listing counts. Default 0.15. 0: every rebuild full.
    /// A cost setting, like the skin horizon: the list after a partial rebuild is the one a
    /// full search of the same listing positions gives, so the DEM keeps its bits; only sums
    /// in array order (the coupling's cell sums) move at round-off with the schedule. Left out
    /// of the written scene at the default, so fingerprints of older scenes are unchanged.
    #[serde(
        default = "d::partial_rebuild_share",
        skip_serializing_if = "d::is_default_partial_rebuild_share"
    )]
    pub partial_rebuild_share: f64,
    /// Coarse-graining factor l [-], >= 1: each simulated grain is a parcel of diameter l d
    /// standing for l^3 real grains of diameter d (`crate::dem::coarse_grain` states the scaling
    /// of the contact, cohesion and drag laws). Default 1: every grain simulated. Left out of the
    /// written scene at 1, so that scenes without the key keep their fingerprint.
    #[serde(
        default = "d::coarse_grain_factor",
        skip_serializing_if = "d::is_unit_factor"
    )]
    pub coarse_grain_factor: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Settle {
    /// Initial snow depth h0 on the lower roof [m]. Default 0.1 m (Table 3, Case 1).
    #[serde(default = "d::initial_depth_m")]
    pub initial_depth_m: f64,
    /// The bed is settled when the mean kinetic energy per particle falls below this [J].
    /// Default 1e-12 J: a 3 mm, 30 kg/m^3 particle (4.2e-7 kg) moving at about 2 mm/s.
    #[serde(default = "d::ke_threshold_j")]
    pub ke_threshold_j: f64,
    /// Longest settling time simulated before giving up [s]. Default 4 s: under the contact-force
    /// cap the coarse-grained Case 1 bed took 3.1 s to rest (validation/cohesion/diary.md).
    #[serde(default = "d::settle_max_time_s")]
    pub max_time_s: f64,
    /// Write a restart checkpoint every this many DEM steps [-].
    #[serde(default = "d::checkpoint_every_steps")]
    pub checkpoint_every_steps: u64,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Couple {
    /// Simulated time at which the coupled run stops [s]. Default 1.0 s, the paper's stable time.
    #[serde(default = "d::end_time_s")]
    pub end_time_s: f64,
    /// DEM steps per CFD step [-]. Default 10, the bottom of the paper's 10-100 (Sect. 4.2): with
    /// the implicit dashpots' step (0.29 T_R) the CFD step is then 2.3e-4 s for Case 1, the
    /// coupling interval of the earlier 50 explicit steps of 0.057 T_R.
    #[serde(default = "d::dem_steps_per_cfd_step")]
    pub dem_steps_per_cfd_step: u32,
    /// Snapshot interval [s] (particles and fields for plots and profiles).
    #[serde(default = "d::snapshot_interval_s")]
    pub snapshot_interval_s: f64,
    /// Restart checkpoint interval [s].
    #[serde(default = "d::checkpoint_interval_s")]
    pub checkpoint_interval_s: f64,
    /// Restart checkpoints kept (the oldest are deleted) [-].
    #[serde(default = "d::keep_checkpoints")]
    pub keep_checkpoints: u32,
    /// Input mode of Fig. 3: 1 initial bed only, 2 bed plus inflow, 3 inflow only.
    #[serde(default = "d::input_mode")]
    pub input_mode: u8,
    /// Particles inserted per second upstream in modes 2 and 3 [1/s] (Table 3: n_t).
    #[serde(default)]
    pub inflow_rate_per_s: f64,
    /// Streamwise extent [x0, x1] of the inflow's insertion box [m from the inlet], with
    /// `inflow_box_z_m`. Left out, the box lies just upwind of the windward wall, from
    /// x0 - 0.25 h to x0 of the windward block (coupling::inflow::insertion_box).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inflow_box_x_m: Option<[f64; 2]>,
    /// Vertical extent [z0, z1] of the inflow's insertion box [m above the ground], with
    /// `inflow_box_x_m`. Left out, 1.1 h to 1.3 h of the windward block's top h.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inflow_box_z_m: Option<[f64; 2]>,
    /// Drag law by name. Default the paper's Eqs. (6-8).
    #[serde(default = "d::drag")]
    pub drag: String,
    /// Void-fraction kernel by name. Default "divided" (volume split by cell overlap).
    #[serde(default = "d::void_fraction")]
    pub void_fraction: String,
    /// Floor of the fluid fraction alpha_F [-]. Default 0.3: below a random close packing's
    /// 0.36 voidage, so it bounds only cells over-filled by the kernel.
    #[serde(default = "d::alpha_min")]
    pub alpha_min: f64,
    /// Air-only spin-up with the bed held still before the two-way run [s]. The no-snow air of
    /// flow0 blows through the bed at full speed; the bed's drag slows the air in it within a
    /// relaxation time rho_F/beta of about 1.5 ms (beta ~ 800 kg/(m^3 s) for the settled bed), so
    /// 20 ms (about 13 of them) lets the air adapt before the grains feel it.
    #[serde(default = "d::spinup_time_s")]
    pub spinup_time_s: f64,
    /// Turbulent dispersion of particles by name. Default none (the paper models none).
    #[serde(default = "d::dispersion")]
    pub dispersion: String,
    /// What the grains' drag does to the air's k and epsilon, by name
    /// (`cfd::turbulence::modulation`): "none" (default, the paper's model) or "drag_sink"
    /// (S_k = -2 beta k / rho_F, S_eps = -2 beta eps / rho_F). Left out of the written scene at
    /// the default, so fingerprints of older scenes are unchanged.
    #[serde(
        default = "d::turbulence_modulation",
        skip_serializing_if = "d::is_default_turbulence_modulation"
    )]
    pub turbulence_modulation: String,
    /// Relative tolerance of the pressure solve in each transient air step [-]: the mass
    /// residual is reduced by this factor. Default 1e-8, the air solver's own default; left out
    /// of the written scene at that value (fingerprints of older scenes unchanged).
    #[serde(
        default = "d::pressure_rel_tol",
        skip_serializing_if = "d::is_default_pressure_rel_tol"
    )]
    pub pressure_rel_tol: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// Width of the depth-profile bins along the roof [m]. Default 0.09 m = 0.1 H.
    #[serde(default = "d::bin_width_m")]
    pub bin_width_m: f64,
    /// Particles slower than this count as resting on the bed [m/s].
    #[serde(default = "d::resting_speed_m_s")]
    pub resting_speed_m_s: f64,
}

/// Defaults. Their reasons are written on the fields they fill.
pub(crate) mod d {
    pub fn span_m() -> f64 {
        0.011
    }
    pub fn min_cell_m() -> f64 {
        0.01
    }
    pub fn growth_ratio() -> f64 {
        1.15
    }
    pub fn max_cell_m() -> f64 {
        0.5
    }
    pub fn roof_max_cell_m() -> f64 {
        0.05
    }
    pub fn materials_file() -> String {
        "zhao2016".into()
    }
    pub fn particle_material() -> String {
        "snow".into()
    }
    pub fn wall_material() -> String {
        "concrete".into()
    }
    pub fn diameter_mean_m() -> f64 {
        0.003
    }
    pub fn diameter_std_m() -> f64 {
        0.05e-3
    }
    pub fn truncation_sigma() -> f64 {
        3.0
    }
    pub fn seed() -> u64 {
        2016
    }
    pub fn air_density() -> f64 {
        1.225
    }
    pub fn air_viscosity() -> f64 {
        1.79e-5
    }
    pub fn turbulence() -> String {
        "realizable_ke".into()
    }
    pub fn gravity() -> f64 {
        9.81
    }
    pub fn reference_speed() -> f64 {
        24.0
    }
    pub fn reference_height() -> f64 {
        10.0
    }
    pub fn power_law_exponent() -> f64 {
        0.16
    }
    pub fn contact() -> String {
        "hertz_mindlin".into()
    }
    pub fn cohesion() -> String {
        "linear_area".into()
    }
    pub fn rolling() -> String {
        "epsd".into()
    }
    pub fn damping() -> String {
        "implicit".into()
    }
    pub fn cohesion_area() -> String {
        "hertz".into()
    }
    pub fn is_default_cohesion_area(s: &str) -> bool {
        s == cohesion_area()
    }
    pub fn friction_normal_force() -> String {
        "contact".into()
    }
    pub fn skin_fraction() -> f64 {
        0.2
    }
    pub fn coarse_grain_factor() -> f64 {
        1.0
    }
    pub fn skin_horizon_steps() -> u32 {
        32
    }
    pub fn is_default_skin_horizon(n: &u32) -> bool {
        *n == skin_horizon_steps()
    }
    pub fn partial_rebuild_share() -> f64 {
        0.15
    }
    pub fn is_default_partial_rebuild_share(x: &f64) -> bool {
        *x == partial_rebuild_share()
    }
    pub fn is_unit_factor(l: &f64) -> bool {
        *l == 1.0
    }
    pub fn pressure_rel_tol() -> f64 {
        1e-8
    }
    pub fn is_default_pressure_rel_tol(t: &f64) -> bool {
        *t == pressure_rel_tol()
    }
    pub fn initial_depth_m() -> f64 {
        0.1
    }
    pub fn ke_threshold_j() -> f64 {
        1e-12
    }
    pub fn settle_max_time_s() -> f64 {
        4.0
    }
    pub fn checkpoint_every_steps() -> u64 {
        20_000
    }
    pub fn end_time_s() -> f64 {
        1.0
    }
    pub fn dem_steps_per_cfd_step() -> u32 {
        10
    }
    pub fn snapshot_interval_s() -> f64 {
        0.05
    }
    pub fn checkpoint_interval_s() -> f64 {
        0.1
    }
    pub fn keep_checkpoints() -> u32 {
        3
    }
    pub fn input_mode() -> u8 {
        1
    }
    pub fn drag() -> String {
        "zhao2016".into()
    }
    pub fn void_fraction() -> String {
        "divided".into()
    }
    pub fn alpha_min() -> f64 {
        0.3
    }
    pub fn spinup_time_s() -> f64 {
        0.02
    }
    pub fn dispersion() -> String {
        "none".into()
    }
    pub fn turbulence_modulation() -> String {
        "none".into()
    }
    pub fn is_default_turbulence_modulation(s: &str) -> bool {
        s == "none"
    }
    pub fn bin_width_m() -> f64 {
        0.09
    }
    pub fn resting_speed_m_s() -> f64 {
        0.05
    }
}

macro_rules! default_from_serde {
    ($($t:ty),*) => {$(
        impl Default for $t {
            fn default() -> Self {
                // An empty table takes every field's serde default, so the two can never disagree.
                toml::from_str("").expect("every field of this table has a default")
            }
        }
    )*};
}
default_from_serde!(MeshParams, Materials, Particles, Air, Inlet, Dem, Settle, Couple, Profile);
