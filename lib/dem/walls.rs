//! Fixed walls: the ground plane and axis-aligned building blocks (boxes in x-z extruded through
//! the periodic span), plus the domain box outside which particles are removed (docs/design.md §3,
//! "Boundaries"). Walls are rigid, fixed and of infinite radius and mass: a particle-wall contact
//! uses R* = r_i, m* = m_i with the wall's material (concrete by default).

use super::vec3::V3;

/// The shape of a wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallShape {
    /// The horizontal plane z = `z_m`, solid below.
    PlaneZ { z_m: f64 },
    /// The block [x0, x1] x [z0, z1] in x-z, extruded in y through the whole span.
    BoxXZ { x0: f64, x1: f64, z0: f64, z1: f64 },
}

/// A wall with its material index (into the material table).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wall {
    pub shape: WallShape,
    pub material: u16,
}

impl Wall {
    /// Whether a sphere centre `p` lies within `reach` [m] of the wall (a superset test, used
    /// at neighbour rebuilds to skip walls a particle cannot touch before the next one).
    #[inline]
    pub fn may_touch(&self, p: V3, reach: f64) -> bool {
        match self.shape {
            WallShape::PlaneZ { z_m } => p[2] - z_m < reach,
            WallShape::BoxXZ { x0, x1, z0, z1 } => {
                !(p[0] < x0 - reach || p[0] > x1 + reach || p[2] < z0 - reach || p[2] > z1 + reach)
            }
        }
    }

    /// Contact of a sphere (centre `p`, radius `r`) with this wall: (unit normal from the wall to
    /// the particle, overlap) if the overlap is positive.
    #[inline(always)]
    pub fn contact(&self, p: V3, r: f64) -> Option<(V3, f64)> {
        match self.shape {
            WallShape::PlaneZ { z_m } => {
                let d = p[2] - z_m;
                if d < r {
                    Some(([0.0, 0.0, 1.0], r - d))
                } else {
                    None
                }
            }
            WallShape::BoxXZ { x0, x1, z0, z1 } => {
                // Quick reject on the bounding box grown by r.
                if p[0] < x0 - r || p[0] > x1 + r || p[2] < z0 - r || p[2] > z1 + r {
                    return None;
                }
                let qx = p[0].clamp(x0, x1);
                let qz = p[2].clamp(z0, z1);
                let dx = p[0] - qx;
                let dz = p[2] - qz;
                let d2 = dx * dx + dz * dz;
                if d2 > 0.0 {
                    if d2 >= r * r {
                        return None;
                    }
                    let d = d2.sqrt();
                    Some(([dx / d, 0.0, dz / d], r - d))
                } else {
                    // Centre inside the block (only after a deep penetration): push out through
                    // the nearest face.
                    let faces = [
                        (p[0] - x0, [-1.0, 0.0, 0.0]),
                        (x1 - p[0], [1.0, 0.0, 0.0]),
                        (p[2] - z0, [0.0, 0.0, -1.0]),
                        (z1 - p[2], [0.0, 0.0, 1.0]),
                    ];
                    let mut best = faces[0];
                    for f in &faces[1..] {
                        if f.0 < best.0 {
                            best = *f;
                        }
                    }
                    Some((best.1, r + best.0))
                }
            }
        }
    }
}

/// The simulated region: periodic in y over [0, span_m), open in x and z; particles whose centre
/// leaves [x_min, x_max] x [z_min, z_max] are removed and counted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    pub x_min: f64,
    pub x_max: f64,
    pub z_min: f64,
    pub z_max: f64,
    /// Spanwise slab width W [m] (periodic).
    pub span_m: f64,
}

impl Domain {
    #[inline(always)]
    pub fn contains(&self, p: V3) -> bool {
        p[0] >= self.x_min && p[0] <= self.x_max && p[2] >= self.z_min && p[2] <= self.z_max
    }
    /// Wrap y into [0, W).
    #[inline(always)]
    pub fn wrap_y(&self, y: f64) -> f64 {
        let w = self.span_m;
        if y >= w {
            y - w
        } else if y < 0.0 {
            y + w
        } else {
            y
        }
    }
    /// Squared distance from b to a, y by minimum image.
    #[inline(always)]
    pub fn distance2(&self, a: V3, b: V3) -> f64 {
        let dx = a[0] - b[0];
        let dy = self.min_image_y(a[1] - b[1]);
        let dz = a[2] - b[2];
        dx * dx + dy * dy + dz * dz
    }
    /// Minimum image of a y separation: dy - w, dy + w or dy as dy lies above half the span,
    /// below minus half of it or between.
    ///
    /// Why without a branch: in a slab a few grains wide about half the listed pairs straddle
    /// the periodic seam, so a branch here is mispredicted about every other pair. The shift
    /// is w times s, s one of 1, -1 or 0, which gives the branch's bits exactly: w * -1 is -w
    /// and dy - (-w) rounds as dy + w; w * 0 is +0 and dy - (+0) is dy, -0 and NaN included.
    #[inline(always)]
    pub fn min_image_y(&self, dy: f64) -> f64 {
        let (w, half) = (self.span_m, 0.5 * self.span_m);
        let s = f64::from(u8::from(dy > half)) - f64::from(u8::from(dy < -half));
        dy - w * s
    }
}

/// A building's walls: the ground z = 0 and one box per block [x0, x1, base, top], all of
/// `material`.
pub fn ground_and_blocks(blocks: impl IntoIterator<Item = [f64; 4]>, material: u16) -> Vec<Wall> {
    let ground = Wall {
        shape: WallShape::PlaneZ { z_m: 0.0 },
        material,
    };
    std::iter::once(ground)
        .chain(blocks.into_iter().map(|[x0, x1, z0, z1]| Wall {
            shape: WallShape::BoxXZ { x0, x1, z0, z1 },
            material,
        }))
        .collect()
}

/// The stepped-roof scene's walls: ground z = 0, a lower block [x_low0, x_step] x [0, h_low] and
/// a higher block [x_step, x_high1] x [0, h_high] (docs/design.md §3 geometry), all of `material`.
pub fn stepped_roof(
    x_low0: f64,
    x_step: f64,
    x_high1: f64,
    h_low: f64,
    h_high: f64,
    material: u16,
) -> Vec<Wall> {
    ground_and_blocks(
        [[x_low0, x_step, 0.0, h_low], [x_step, x_high1, 0.0, h_high]],
        material,
    )
}
