//! The discrete element method for the snow particles (Sect. 2.2, 2.4; docs/design.md §3 "DEM contact").
//!
//! Typical use by a stage (all inputs are plain structs, filled by the scene parser):
//!
//! ```no_run
//! use snowdrift::dem::*;
//! use snowdrift::dem::settle::*;
//! use snowdrift::dem::stability::*;
//! let mats = MaterialTable::zhao2016(); // or MaterialTable::new(materials, &interactions)?
//! let d = DiameterDistribution::zhao2016();
//! let snow = &mats.materials[0];
//! let t_r = rayleigh_time_step(0.5 * d.min_m(), snow.density_kg_m3, snow.shear_modulus_pa(),
//!     snow.poisson_ratio);
//! let f_max = max_stable_dt_fraction(&StabilityParams::for_bed(snow.clone(),
//!     *mats.interaction(0, 0), 0.5 * d.min_m(), true, 0.1));
//! let cfg = DemConfig {
//!     dt_s: f_max * t_r,
//!     gravity_m_s2: [0.0, 0.0, -9.81],
//!     domain: Domain { x_min: 0.0, x_max: 31.0, z_min: -0.1, z_max: 10.0, span_m: 0.011 },
//!     skin_m: 0.3e-3,
//!     skin_horizon_steps: 32,
//!     partial_rebuild_share: 0.15,
//!     contact: ContactModelSpec::from_names("hertz_mindlin", "linear_area", "cdt", false).unwrap(),
//!     blowup: BlowupLimits::default(),
//!     implicit_damping: true,
//! };
//! let walls = walls::stepped_roof(8.0, 10.7, 12.5, 0.9, 1.8, 1);
//! let mut world = World::new(cfg, mats, walls, DemRng::new(2016, 0)).unwrap();
//! let n = particles_for_depth(2.7, 0.011, 0.1, 0.6, &d);
//! fill_lattice(&mut world, &FillSpec {
//!     region: FillRegion { x0_m: 8.0, x1_m: 10.7, z0_m: 0.9, z1_m: 1.2 },
//!     n_particles: n, diameters: d, material: 0, spacing_factor: 1.05, jitter: 0.9,
//! }).unwrap();
//! let crit = SettleCriteria { ke_per_particle_j: 1e-13, min_steps: 1000,
//!     max_steps: 1_000_000, check_every: 500 };
//! let report = settle(&mut world, &crit, |_w, _steps, _ke| {}).unwrap();
//! let diag = bed_diagnostics(&world, 8.0, 10.7, 0.9);
//! let state: DemState = world.export_state(); // -> HDF5
//! world.import_state(&state).unwrap();         // <- HDF5, bit-identical continuation
//! world.step().unwrap();
//! ```
//!
//! Indices into `world.particles` are valid between two steps only (removal and the cell-order
//! permutation at list rebuilds happen inside `step`); ids are permanent.

// `!(x > 0.0)` checks are deliberate: they reject NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[macro_use]
mod avx2;
pub mod blowup;
pub mod coarse_grain;
pub mod contact;
pub mod forces;
pub mod implicit;
pub mod integrator;
pub mod material;
pub mod neighbours;
pub mod particles;
mod removal;
pub mod rng;
pub mod settle;
pub mod stability;
pub mod state;
pub mod vec3;
pub mod walls;

pub use blowup::{BlowupError, BlowupLimits};
pub use coarse_grain::CoarseGrain;
pub use contact::{
    CohesionArea, CohesionKind, ContactModelSpec, FrictionNormalForce, NormalKind, RollingKind,
};
pub use integrator::{rayleigh_time_step, DemConfig, PhaseTimings, StepInfo, World};
pub use material::{Interaction, Material, MaterialTable, PairParams};
pub use particles::{DiameterDistribution, Particles};
pub use rng::{DemRng, RngState};
pub use state::{DemState, PairContacts, WallContacts};
pub use walls::{Domain, Wall, WallShape};
