//! Blow-up detection: a failing step is reported with the step, the quantity and its value,
//! never as a silent NaN (docs/design.md §3, "Time step").

use super::particles::Particles;

/// Limits of the detector. Each test can be switched off with an infinite limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlowupLimits {
    /// Largest allowed overlap / smaller radius (default 0.1).
    pub max_overlap_ratio: f64,
    /// Largest allowed particle speed [m/s] (default 100 m/s: four times the 24 m/s reference
    /// wind, far above any saltation speed).
    pub max_speed_m_s: f64,
    /// Window length [steps] of the kinetic-energy growth test (default 1000).
    pub ke_window_steps: u64,
    /// Error if the mean kinetic energy of a window exceeds this factor times that of the
    /// previous window (default 100; free fall from rest gives 7, a numerical instability
    /// grows by orders of magnitude per window) ...
    pub ke_growth_factor: f64,
    /// ... and the window's mean kinetic energy per particle exceeds this floor [J] (default
    /// 1e-9 J, about a 3 mm snow grain at 0.07 m/s), so that growth from rest is not an error.
    pub ke_floor_j: f64,
}

impl Default for BlowupLimits {
    fn default() -> Self {
        BlowupLimits {
            max_overlap_ratio: 0.1,
            max_speed_m_s: 100.0,
            ke_window_steps: 1000,
            ke_growth_factor: 100.0,
            ke_floor_j: 1e-9,
        }
    }
}

/// A numerical failure of the DEM step.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("DEM step {step} (t = {time_s:.6e} s): {quantity} = {value:.6e} exceeds the limit {limit:.6e}{detail}")]
pub struct BlowupError {
    pub step: u64,
    pub time_s: f64,
    pub quantity: String,
    pub value: f64,
    pub limit: f64,
    /// Extra context (particle ids).
    pub detail: String,
}

/// Running state of the kinetic-energy window test (part of the checkpointed state).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KeMonitor {
    /// Sum of the per-step kinetic energy over the current window [J].
    pub window_sum_j: f64,
    /// Steps accumulated in the current window.
    pub window_steps: u64,
    /// Mean kinetic energy of the previous complete window [J] (negative: none yet).
    pub previous_mean_j: f64,
    /// Kinetic energy (translational + rotational) at the last step [J].
    pub last_ke_j: f64,
}

impl KeMonitor {
    pub fn new() -> Self {
        KeMonitor {
            previous_mean_j: -1.0,
            ..Default::default()
        }
    }
}

/// Total kinetic energy, translational + rotational [J], summed in array order.
pub fn kinetic_energy(p: &Particles) -> (f64, f64) {
    kinetic_energy_where(p, |_| true).0
}

/// Translational and rotational kinetic energy [J] of the particles whose index passes
/// `keep`, and how many passed.
pub fn kinetic_energy_where(p: &Particles, keep: impl Fn(usize) -> bool) -> ((f64, f64), usize) {
    let mut kt = 0.0;
    let mut kr = 0.0;
    let mut n = 0;
    for i in (0..p.len()).filter(|&i| keep(i)) {
        n += 1;
        let v = p.vel[i];
        let w = p.omega[i];
        kt += 0.5 * p.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        kr += 0.5 * (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) / p.inv_inertia[i];
    }
    ((kt, kr), n)
}
