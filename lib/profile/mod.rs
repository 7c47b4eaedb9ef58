//! Snow depth on the lower roof from particles at rest on the bed (Sect. 4.4, docs/design.md §3 "Depth
//! profile"), its metrics (peak, erosion at the step, evolution, stable state; Sect. 3.5
//! principle 1), the roof snow load, and the ASCE 7 / EN 1991-1-3 code shapes for the same roof.
//!
//! Everything takes plain slices (particle x, z, radius, optional y and speed), so it does not
//! depend on the DEM's types.

pub mod codes;
pub mod depth;
pub mod flow_maps;
pub mod load;
pub mod metrics;
pub mod output;
pub mod pipeline;
pub mod reach;
pub mod recirculation;
pub mod resting;
pub mod sphere;
pub mod stable;
pub mod stable_charts;
pub mod strip;
pub mod trend;
pub mod window;

pub use depth::{depth_profile, DepthOptions, DepthProfile};
pub use load::{load_dem_kn_m2, load_real_kn_m2, G_M_S2};
pub use metrics::{ProfileMetrics, Snapshot};
pub use resting::{resting_mask, speeds_from_velocity, ParticleView, RestRule};
pub use stable::{
    detect_stable, last_window_means, StableMeasure, StableRule, StableState, WindowMean,
};
pub use strip::RoofStrip;
pub use trend::{split_trend, Hindrance, TrendSplit};

/// Bad input to a profile computation; the message names the quantity.
#[derive(Debug, thiserror::Error)]
pub enum ProfileError {
    #[error("profile: {0}")]
    Input(String),
    #[error("profile: cannot write {path}: {message}")]
    Io { path: String, message: String },
}
