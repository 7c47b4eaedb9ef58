//! Depth profile s(x) over the lower roof by two measures.
//!
//! Measure 1 (volume): the particle volume in each bin column — each resting particle's volume
//! shared between bins by the exact slice of the sphere in the bin — divided by (bin width * W)
//! and by the bed's settled solid fraction phi, so that the initial bed gives s = h0 when phi is
//! measured on it (docs/design.md §3, "Depth profile").
//! Measure 2 (surface): the top-surface height. Each bin is cut into sub-columns about one mean
//! particle diameter wide; in each, the top is the highest particle top (z + r) of the resting
//! particles whose centre lies in it (the roof, 0, if none); the bin's surface height is the
//! median of its sub-column tops, minus z_roof. The median ignores a lone particle perched on
//! the surface and a lone gap, and for a flat packed bed it is the height of its top layer.

use super::resting::{resting_mask, ParticleView, RestRule};
use super::sphere::{sphere_volume, sphere_volume_in_box, sphere_volume_in_slab};
use super::strip::RoofStrip;
use super::ProfileError;

/// Options of the depth profile.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepthOptions {
    /// Requested bin width; the roof is cut into round(L / width) equal bins (actual width in
    /// the result).
    pub bin_width_m: f64,
    /// Settled solid fraction phi of the bed.
    pub solid_fraction: f64,
    pub rest: RestRule,
}

/// s(x) by both measures, with the bins and counts.
#[derive(Clone, Debug, serde::Serialize)]
pub struct DepthProfile {
    pub strip: RoofStrip,
    pub options: DepthOptions,
    pub bin_width_m: f64,
    pub x_edges_m: Vec<f64>,
    pub x_centres_m: Vec<f64>,
    /// Measure 1, m.
    pub s_volume_m: Vec<f64>,
    /// Measure 2, m.
    pub s_surface_m: Vec<f64>,
    /// Resting particles with their centre in each bin.
    pub count: Vec<usize>,
    pub n_resting: usize,
    /// Total resting particle volume on the roof strip, m^3.
    pub resting_volume_m3: f64,
}

impl DepthProfile {
    pub fn x_over_h(&self) -> Vec<f64> {
        self.x_centres_m
            .iter()
            .map(|x| (x - self.strip.x0_m) / self.strip.h_m)
            .collect()
    }
    /// s/S_d with S_d the initial depth (Sect. 4.4: for the simulation S_d is h0).
    pub fn s_over_sd(&self, s_d_m: f64) -> Vec<f64> {
        self.s_volume_m.iter().map(|s| s / s_d_m).collect()
    }
    /// s/s_max (principle 1 of Sect. 3.5); all zeros for an empty roof.
    pub fn s_over_smax(&self) -> Vec<f64> {
        let m = self.s_volume_m.iter().cloned().fold(0.0, f64::max);
        self.s_volume_m
            .iter()
            .map(|s| if m > 0.0 { s / m } else { 0.0 })
            .collect()
    }
}

/// Compute the depth profile of the particles resting on the lower roof.
pub fn depth_profile(
    p: &ParticleView,
    strip: &RoofStrip,
    opt: &DepthOptions,
) -> Result<DepthProfile, ProfileError> {
    if !(strip.length_m > 0.0 && strip.span_m > 0.0 && strip.h_m > 0.0) {
        return Err(ProfileError::Input(format!(
            "roof length {} m, span {} m and H {} m must be positive",
            strip.length_m, strip.span_m, strip.h_m
        )));
    }
    if !(opt.bin_width_m > 0.0 && opt.bin_width_m <= strip.length_m) {
        return Err(ProfileError::Input(format!(
            "bin width {} m must be in (0, L = {} m]",
            opt.bin_width_m, strip.length_m
        )));
    }
    if !(opt.solid_fraction > 0.0 && opt.solid_fraction <= 1.0) {
        return Err(ProfileError::Input(format!(
            "solid fraction {} must be in (0, 1]",
            opt.solid_fraction
        )));
    }
    let resting = resting_mask(p, strip, &opt.rest)?;
    let nb = ((strip.length_m / opt.bin_width_m).round() as usize).max(1);
    let w = strip.length_m / nb as f64;
    let edges: Vec<f64> = (0..=nb).map(|b| strip.x0_m + w * b as f64).collect();
    let centres: Vec<f64> = (0..nb).map(|b| strip.x0_m + w * (b as f64 + 0.5)).collect();
    let mut vol = vec![0.0; nb];
    let mut count = vec![0usize; nb];
    let mut n_resting = 0;
    let mut d_sum = 0.0;
    let bin_of = |x: f64| (((x - strip.x0_m) / w).floor().max(0.0) as usize).min(nb - 1);
    for i in (0..p.len()).filter(|&i| resting[i]) {
        n_resting += 1;
        d_sum += 2.0 * p.radius[i];
        let (x, r) = (p.x[i], p.radius[i]);
        let b0 = bin_of(x - r);
        let b1 = bin_of(x + r);
        for b in b0..=b1 {
            vol[b] += sphere_volume_in_slab(x, r, edges[b], edges[b + 1]);
        }
        if x >= strip.x0_m && x <= strip.x0_m + strip.length_m {
            count[bin_of(x)] += 1;
        }
    }
    let denom = w * strip.span_m * opt.solid_fraction;
    let s_volume: Vec<f64> = vol.iter().map(|v| v / denom).collect();

    // Measure 2: sub-columns of about one mean diameter.
    let d_mean = if n_resting > 0 {
        d_sum / n_resting as f64
    } else {
        w
    };
    let nsub = ((w / d_mean).round() as usize).max(1);
    let wsub = w / nsub as f64;
    let mut tops = vec![strip.z_roof_m; nb * nsub];
    for i in (0..p.len()).filter(|&i| resting[i]) {
        let x = p.x[i];
        if x < strip.x0_m || x > strip.x0_m + strip.length_m {
            continue;
        }
        let b = bin_of(x);
        let sub = (((x - edges[b]) / wsub).floor().max(0.0) as usize).min(nsub - 1);
        let t = &mut tops[b * nsub + sub];
        *t = t.max(p.z[i] + p.radius[i]);
    }
    let s_surface: Vec<f64> = (0..nb)
        .map(|b| {
            let mut col: Vec<f64> = tops[b * nsub..(b + 1) * nsub].to_vec();
            col.sort_by(|a, c| a.total_cmp(c));
            let m = if nsub % 2 == 1 {
                col[nsub / 2]
            } else {
                0.5 * (col[nsub / 2 - 1] + col[nsub / 2])
            };
            m - strip.z_roof_m
        })
        .collect();
    Ok(DepthProfile {
        strip: *strip,
        options: *opt,
        bin_width_m: w,
        x_edges_m: edges,
        x_centres_m: centres,
        s_volume_m: s_volume,
        s_surface_m: s_surface,
        count,
        n_resting,
        resting_volume_m3: vol.iter().sum(),
    })
}

/// Solid fraction of the particles inside the box [x_lo, x_hi] x [z_lo, z_hi] over the slab
/// width W: sum of the exact-to-quadrature sphere-box volumes / (box area * W). Measure it on
/// the settled bed away from the roof, the walls and the free surface (a few diameters in) to
/// get the bulk phi of measure 1.
pub fn solid_fraction_in_box(
    p: &ParticleView,
    span_m: f64,
    x_lo: f64,
    x_hi: f64,
    z_lo: f64,
    z_hi: f64,
) -> Result<f64, ProfileError> {
    p.validate()?;
    if !(x_hi > x_lo && z_hi > z_lo && span_m > 0.0) {
        return Err(ProfileError::Input(format!(
            "solid-fraction box x [{x_lo}, {x_hi}] z [{z_lo}, {z_hi}] span {span_m} is empty"
        )));
    }
    let mut v = 0.0;
    for i in 0..p.len() {
        let (x, z, r) = (p.x[i], p.z[i], p.radius[i]);
        if x + r <= x_lo || x - r >= x_hi || z + r <= z_lo || z - r >= z_hi {
            continue;
        }
        v += if x - r >= x_lo && x + r <= x_hi && z - r >= z_lo && z + r <= z_hi {
            sphere_volume(r)
        } else {
            sphere_volume_in_box(x, z, r, x_lo, x_hi, z_lo, z_hi)
        };
    }
    Ok(v / ((x_hi - x_lo) * (z_hi - z_lo) * span_m))
}

/// The phi that makes measure 1 return h0 on the initial bed: total particle volume on the roof
/// / (L * W * h0). Use when h0 is the prescribed depth of the generated bed.
pub fn solid_fraction_from_initial(total_volume_m3: f64, strip: &RoofStrip, h0_m: f64) -> f64 {
    total_volume_m3 / (strip.length_m * strip.span_m * h0_m)
}
