//! Distance from each cell centre to the nearest wall, for the SST blending functions F1 and F2.
//!
//! Walls are the faces between a fluid and a solid cell and the domain sides marked as walls.
//! The distance is exact to those straight segments (point-to-segment), found by testing every
//! wall face: the 2D meshes here have at most a few thousand wall faces, and the field is made
//! once per solver.

use crate::mesh::Grid;

/// Which sides of the domain are walls.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WallSides {
    pub west: bool,
    pub east: bool,
    pub south: bool,
    pub north: bool,
}

/// A wall face: a segment from (x0, z0) to (x1, z1) [m].
type Segment = (f64, f64, f64, f64);

fn wall_faces(g: &Grid, sides: WallSides) -> Vec<Segment> {
    let (nx, nz) = (g.nx(), g.nz());
    let solid = |i: usize, k: usize| g.solid[i + nx * k];
    let mut out = Vec::new();
    for k in 0..nz {
        for i in 0..=nx {
            let wall = if i == 0 {
                sides.west && !solid(0, k)
            } else if i == nx {
                sides.east && !solid(nx - 1, k)
            } else {
                solid(i - 1, k) != solid(i, k)
            };
            if wall {
                out.push((g.xf[i], g.zf[k], g.xf[i], g.zf[k + 1]));
            }
        }
    }
    for k in 0..=nz {
        for i in 0..nx {
            let wall = if k == 0 {
                sides.south && !solid(i, 0)
            } else if k == nz {
                sides.north && !solid(i, nz - 1)
            } else {
                solid(i, k - 1) != solid(i, k)
            };
            if wall {
                out.push((g.xf[i], g.zf[k], g.xf[i + 1], g.zf[k]));
            }
        }
    }
    out
}

fn segment_distance(px: f64, pz: f64, (x0, z0, x1, z1): Segment) -> f64 {
    let (dx, dz) = (x1 - x0, z1 - z0);
    let len2 = dx * dx + dz * dz;
    let t = if len2 > 0.0 {
        (((px - x0) * dx + (pz - z0) * dz) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (qx, qz) = (x0 + t * dx - px, z0 + t * dz - pz);
    (qx * qx + qz * qz).sqrt()
}

/// Wall distance [m] of every cell (`i + nx k`); 0 in solid cells, infinity with no wall.
pub fn wall_distance(g: &Grid, sides: WallSides) -> Vec<f64> {
    let faces = wall_faces(g, sides);
    let nx = g.nx();
    (0..g.n_cells())
        .map(|c| {
            if g.solid[c] {
                return 0.0;
            }
            let (px, pz) = (g.xc(c % nx), g.zc(c / nx));
            faces
                .iter()
                .map(|&f| segment_distance(px, pz, f))
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_and_step_distances_are_exact() {
        // Channel 0..4 x 0..2 with walls below and above: y = min(z, 2 - z).
        let g = Grid::uniform(8, 4, 4.0, 2.0, 1.0);
        let sides = WallSides {
            south: true,
            north: true,
            ..Default::default()
        };
        let d = wall_distance(&g, sides);
        for k in 0..4 {
            let z = g.zc(k);
            assert!((d[3 + 8 * k] - z.min(2.0 - z)).abs() < 1e-12);
        }
        // A block (solid) in the lower left quarter: the cell diagonally off its corner is at
        // the corner distance.
        let mut g = Grid::uniform(4, 4, 4.0, 4.0, 1.0);
        g.mark_solid_box(0.0, 2.0, 0.0, 2.0);
        let d = wall_distance(&g, WallSides::default());
        assert_eq!(d[0], 0.0);
        // Cell (2, 2), centre (2.5, 2.5): corner (2, 2) at sqrt(0.5).
        assert!((d[2 + 4 * 2] - 0.5f64.sqrt()).abs() < 1e-12);
        // Cell (1, 3), centre (1.5, 3.5): the block's top at 1.5.
        assert!((d[1 + 4 * 3] - 1.5).abs() < 1e-12);
        // No wall at all.
        let g = Grid::uniform(2, 2, 1.0, 1.0, 1.0);
        assert!(wall_distance(&g, WallSides::default())[0].is_infinite());
    }
}
