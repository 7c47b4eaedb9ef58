//! Which particles count as "resting on the bed".
//!
//! Rule (docs/design.md §3 "Depth profile"; the paper says only "at rest"): a particle rests on the bed
//! if (1) its speed is below `max_speed_m_per_s` (if speeds are given), and (2) it is connected
//! to the lower roof through a chain of contacts between such slow particles, the chain starting
//! at a particle that touches the roof surface (bottom within `gap_fraction * r` of z_roof)
//! inside the roof's x range. Two particles touch if their centre distance is at most
//! (r_i + r_j)(1 + gap_fraction). With `y` given the distance is 3D with the slab's periodic
//! wrap in y; without `y` it is the x-z distance, which can only accept more pairs (a
//! projection never lengthens a distance). Slow particles lying in the air above the bed without
//! contact (rare) and saltating or suspended particles are excluded.

use super::strip::RoofStrip;
use super::ProfileError;

/// Particle arrays (SoA) in metres and m/s.
#[derive(Clone, Copy, Debug)]
pub struct ParticleView<'a> {
    pub x: &'a [f64],
    pub z: &'a [f64],
    pub radius: &'a [f64],
    /// Spanwise position (periodic with the strip's span); optional.
    pub y: Option<&'a [f64]>,
    /// Speed |v| per particle; `None` skips the speed test.
    pub speed: Option<&'a [f64]>,
}

impl<'a> ParticleView<'a> {
    pub fn len(&self) -> usize {
        self.x.len()
    }
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    pub(crate) fn validate(&self) -> Result<(), ProfileError> {
        let n = self.x.len();
        let check = |name: &str, len: usize| {
            if len != n {
                Err(ProfileError::Input(format!(
                    "particle array '{name}' has {len} entries, x has {n}"
                )))
            } else {
                Ok(())
            }
        };
        check("z", self.z.len())?;
        check("radius", self.radius.len())?;
        if let Some(y) = self.y {
            check("y", y.len())?;
        }
        if let Some(s) = self.speed {
            check("speed", s.len())?;
        }
        for i in 0..n {
            if !(self.x[i].is_finite() && self.z[i].is_finite() && self.radius[i] > 0.0) {
                return Err(ProfileError::Input(format!(
                    "particle {i}: x {} z {} radius {} (need finite position, radius > 0)",
                    self.x[i], self.z[i], self.radius[i]
                )));
            }
        }
        Ok(())
    }
}

/// |v| from velocity components.
pub fn speeds_from_velocity(vx: &[f64], vy: &[f64], vz: &[f64]) -> Vec<f64> {
    vx.iter()
        .zip(vy)
        .zip(vz)
        .map(|((a, b), c)| (a * a + b * b + c * c).sqrt())
        .collect()
}

/// Thresholds of the resting rule.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestRule {
    /// Default 0.1 m/s: well below saltation speeds (~1 m/s and up at v_b = 24 m/s) and above
    /// the creep and contact jitter of a settled, sheared bed.
    pub max_speed_m_per_s: f64,
    /// Contact tolerance as a fraction of the radii; default 0.05 (cohesive contacts overlap,
    /// so a small gap only absorbs output rounding).
    pub gap_fraction: f64,
}

impl Default for RestRule {
    fn default() -> Self {
        Self {
            max_speed_m_per_s: 0.1,
            gap_fraction: 0.05,
        }
    }
}

/// `true` for each particle resting on the lower-roof bed, by the rule in the module docs.
pub fn resting_mask(
    p: &ParticleView,
    strip: &RoofStrip,
    rule: &RestRule,
) -> Result<Vec<bool>, ProfileError> {
    p.validate()?;
    let n = p.len();
    let r_max = p.radius.iter().cloned().fold(0.0, f64::max);
    let (xa, xb) = (strip.x0_m - r_max, strip.x0_m + strip.length_m + r_max);
    let candidate: Vec<bool> = (0..n)
        .map(|i| {
            let slow = p
                .speed
                .is_none_or(|s| s[i].is_finite() && s[i] < rule.max_speed_m_per_s);
            slow && p.x[i] >= xa && p.x[i] <= xb && p.z[i] >= strip.z_roof_m - p.radius[i]
        })
        .collect();
    // Cell hash in x-z with cells of one contact range; candidates only.
    let cell = 2.0 * r_max * (1.0 + rule.gap_fraction);
    if cell <= 0.0 {
        return Ok(vec![false; n]);
    }
    let z_top = (0..n)
        .filter(|&i| candidate[i])
        .map(|i| p.z[i])
        .fold(strip.z_roof_m, f64::max);
    let ncx = (((xb - xa) / cell).floor() as usize) + 1;
    let ncz = (((z_top - (strip.z_roof_m - r_max)) / cell).floor() as usize) + 1;
    let cell_of = |i: usize| {
        let cx = (((p.x[i] - xa) / cell).floor().max(0.0) as usize).min(ncx - 1);
        let cz = (((p.z[i] - (strip.z_roof_m - r_max)) / cell)
            .floor()
            .max(0.0) as usize)
            .min(ncz - 1);
        (cx, cz)
    };
    // Counting sort into cells (fixed order: result independent of any threading).
    let mut start = vec![0usize; ncx * ncz + 1];
    for i in (0..n).filter(|&i| candidate[i]) {
        let (cx, cz) = cell_of(i);
        start[cx + ncx * cz + 1] += 1;
    }
    for c in 0..ncx * ncz {
        start[c + 1] += start[c];
    }
    let mut fill = start.clone();
    let mut members = vec![0usize; start[ncx * ncz]];
    for i in (0..n).filter(|&i| candidate[i]) {
        let (cx, cz) = cell_of(i);
        let c = cx + ncx * cz;
        members[fill[c]] = i;
        fill[c] += 1;
    }
    let touches = |i: usize, j: usize| {
        let dx = p.x[i] - p.x[j];
        let dz = p.z[i] - p.z[j];
        let mut d2 = dx * dx + dz * dz;
        if let Some(y) = p.y {
            let mut dy = y[i] - y[j];
            if strip.span_m > 0.0 {
                dy -= strip.span_m * (dy / strip.span_m).round();
            }
            d2 += dy * dy;
        }
        let reach = (p.radius[i] + p.radius[j]) * (1.0 + rule.gap_fraction);
        d2 <= reach * reach
    };
    let mut resting = vec![false; n];
    let mut stack = Vec::new();
    for i in 0..n {
        let on_roof = candidate[i]
            && p.x[i] >= strip.x0_m
            && p.x[i] <= strip.x0_m + strip.length_m
            && p.z[i] - p.radius[i] <= strip.z_roof_m + rule.gap_fraction * p.radius[i];
        if on_roof {
            resting[i] = true;
            stack.push(i);
        }
    }
    while let Some(i) = stack.pop() {
        let (cx, cz) = cell_of(i);
        for gz in cz.saturating_sub(1)..=(cz + 1).min(ncz - 1) {
            for gx in cx.saturating_sub(1)..=(cx + 1).min(ncx - 1) {
                let c = gx + ncx * gz;
                for &j in &members[start[c]..start[c + 1]] {
                    if !resting[j] && touches(i, j) {
                        resting[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
    }
    Ok(resting)
}
