//! The lower roof strip the profile measures on: shared by the depth profile (`depth.rs`) and
//! the resting test (`resting.rs`).

/// The lower roof as the depth profile sees it (metres).
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoofStrip {
    /// Windward edge of the lower roof.
    pub x0_m: f64,
    /// Roof length L (to the step wall).
    pub length_m: f64,
    /// Roof surface height z_roof.
    pub z_roof_m: f64,
    /// Slab width W (spanwise periodic).
    pub span_m: f64,
    /// Length scale H for x/H (lower roof height, docs/design.md §3).
    pub h_m: f64,
}
