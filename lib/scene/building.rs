//! The building as a union of rectangular blocks in the x-z plane (issue 23): each block spans
//! [x0, x1] along the wind and [base, height] up from the ground (base > 0 for a canopy or an
//! overhang). The stepped roof of `[geometry]`'s five roof keys is one instance: its lower roof
//! and its higher roof, the lower one snow-covered. The mesh refines at every block face, top and
//! base; the DEM has one wall per block; the rules below keep the union unambiguous and
//! resolvable by the mesh.
//!
//! A roof surface is the part of a block's top that no other block covers; the snow-covered
//! ones carry the initial bed, and the first of them (in block order) is the drift roof whose
//! height is the scene's H.

use super::types::Geometry;

/// One block [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block {
    pub x0_m: f64,
    pub x1_m: f64,
    pub base_m: f64,
    pub height_m: f64,
    /// The block's top carries the initial snow.
    pub snow: bool,
    /// Initial bed depth on this block [m]; None: settle.initial_depth_m.
    pub snow_depth_m: Option<f64>,
}

impl Block {
    pub fn width_m(&self) -> f64 {
        self.x1_m - self.x0_m
    }
}

/// The blocks of a building, in the order given.
#[derive(Clone, Debug, PartialEq)]
pub struct Building {
    pub blocks: Vec<Block>,
}

/// What a roof surface meets at its leeward end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Leeward {
    /// The roof's edge: the air and the snow leave it.
    Edge,
    /// A taller block on the ground right behind it, `height_m` above the roof.
    Step { height_m: f64, upper_length_m: f64 },
    /// A block resting on the roof at its end (a parapet), `height_m` above the roof.
    Parapet { height_m: f64, width_m: f64 },
}

/// The part of a block's top no other block covers [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RoofSurface {
    /// Index of the block whose top it is.
    pub block: usize,
    pub x0_m: f64,
    pub x1_m: f64,
    pub z_m: f64,
    /// x1 - x0, or the stepped roof's own `lower_roof_length_m` (the same to round-off, kept
    /// exact so a stepped scene computes what it did before blocks).
    pub length_m: f64,
    pub snow: bool,
    pub snow_depth_m: Option<f64>,
    pub leeward: Leeward,
    /// The top of what rises at the leeward end (infinite past an open edge): the bed of this
    /// roof lies below it.
    pub ceiling_m: f64,
}

impl RoofSurface {
    /// Whether x lies over the surface.
    pub fn spans(&self, x: f64) -> bool {
        x >= self.x0_m && x <= self.x1_m
    }
}

/// A rule a block breaks: `index` into the blocks, `rule` in words.
#[derive(Clone, Debug, PartialEq)]
pub struct BlockError {
    pub index: usize,
    pub rule: String,
}

impl std::fmt::Display for BlockError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "geometry.block[{}]: {}", self.index, self.rule)
    }
}

/// Length of the overlap of [a0, a1] and [b0, b1] (negative: the gap between them).
fn overlap(a0: f64, a1: f64, b0: f64, b1: f64) -> f64 {
    a1.min(b1) - a0.max(b0)
}

fn sorted_unique(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

impl Building {
    /// The stepped roof of the five `[geometry]` roof keys: the lower roof (snow-covered) and,
    /// right behind it, the higher roof. A key not given reads as 0 (the scene's rules refuse
    /// such a scene before anything is built from it).
    pub fn stepped(g: &Geometry) -> Self {
        let v = |k: Option<f64>| k.unwrap_or(0.0);
        let (x0, h_low) = (v(g.lower_roof_x_m), v(g.lower_roof_height_m));
        let h_high = v(g.higher_roof_height_m);
        let x1 = x0 + v(g.lower_roof_length_m);
        Building {
            blocks: vec![
                Block {
                    x0_m: x0,
                    x1_m: x1,
                    base_m: 0.0,
                    height_m: h_low,
                    snow: true,
                    snow_depth_m: None,
                },
                Block {
                    x0_m: x1,
                    x1_m: x1 + v(g.higher_roof_length_m),
                    base_m: 0.0,
                    height_m: h_high,
                    snow: false,
                    snow_depth_m: None,
                },
            ],
        }
    }

    /// Every block face along the wind [m], sorted, each once.
    pub fn faces_x(&self) -> Vec<f64> {
        sorted_unique(self.blocks.iter().flat_map(|b| [b.x0_m, b.x1_m]).collect())
    }

    /// The ground and every block's base and top [m], sorted, each once.
    pub fn levels_z(&self) -> Vec<f64> {
        let mut v = vec![0.0];
        v.extend(self.blocks.iter().flat_map(|b| [b.base_m, b.height_m]));
        sorted_unique(v)
    }

    /// The building's extent along the wind [m].
    pub fn extent_x(&self) -> (f64, f64) {
        self.blocks
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), k| {
                (a.min(k.x0_m), b.max(k.x1_m))
            })
    }

    /// The windward block: the first the wind meets (smallest x0, then the tallest there).
    pub fn windward_block(&self) -> &Block {
        self.blocks
            .iter()
            .min_by(|a, b| {
                a.x0_m
                    .total_cmp(&b.x0_m)
                    .then(b.height_m.total_cmp(&a.height_m))
            })
            .expect("a building has a block")
    }

    /// Every roof surface: each block's top less what other blocks resting on it or rising
    /// through its level cover, in block order and then along the wind.
    pub fn roof_surfaces(&self) -> Vec<RoofSurface> {
        let mut out = vec![];
        for (i, b) in self.blocks.iter().enumerate() {
            let z = b.height_m;
            let mut pieces = vec![(b.x0_m, b.x1_m)];
            for (j, c) in self.blocks.iter().enumerate() {
                if j == i || !(c.base_m <= z && c.height_m > z) {
                    continue;
                }
                pieces = pieces
                    .into_iter()
                    .flat_map(|(a0, a1)| {
                        let left = (a0, a1.min(c.x0_m));
                        let right = (a0.max(c.x1_m), a1);
                        [left, right].into_iter().filter(|(p0, p1)| p1 > p0)
                    })
                    .collect();
            }
            for (x0_m, x1_m) in pieces {
                let (leeward, ceiling_m) = self.leeward_feature(i, x1_m, z);
                out.push(RoofSurface {
                    block: i,
                    x0_m,
                    x1_m,
                    z_m: z,
                    length_m: x1_m - x0_m,
                    snow: b.snow,
                    snow_depth_m: b.snow_depth_m,
                    leeward,
                    ceiling_m,
                });
            }
        }
        out
    }

    /// The snow-covered roof surfaces.
    pub fn snow_surfaces(&self) -> Vec<RoofSurface> {
        self.roof_surfaces()
            .into_iter()
            .filter(|r| r.snow)
            .collect()
    }

    /// What a surface of block `i` ending at `x1` and level `z` meets at its leeward end, and
    /// the top of it: a block that touches it there and rises above it, resting on the roof (a
    /// parapet) or not (a step).
    fn leeward_feature(&self, i: usize, x1: f64, z: f64) -> (Leeward, f64) {
        const TOUCH_M: f64 = 1e-9;
        let rising_from = |level: f64| {
            self.blocks.iter().enumerate().find(|(j, c)| {
                *j != i && (c.x0_m - x1).abs() < TOUCH_M && c.base_m <= level && c.height_m > level
            })
        };
        let Some((_, c)) = rising_from(z) else {
            return (Leeward::Edge, f64::INFINITY);
        };
        // The wall is as tall as the stack of blocks on its face: follow them upward.
        let mut top = c.height_m;
        while let Some((_, d)) = rising_from(top) {
            top = d.height_m;
        }
        let b = &self.blocks[i];
        // A parapet rests on this block's own top; a block whose face only meets the roof's
        // end (a wall from the ground, an overhang at roof level) is a step.
        let feature = if (c.base_m - z).abs() < TOUCH_M && c.x0_m < b.x1_m - TOUCH_M {
            Leeward::Parapet {
                height_m: top - z,
                width_m: c.width_m(),
            }
        } else {
            Leeward::Step {
                height_m: top - z,
                upper_length_m: c.width_m(),
            }
        };
        (feature, top)
    }

    /// The rules, in the order a block is checked: its own size, the domain, then every other
    /// block (overlap, and a gap the mesh cannot resolve). `min_cell_m` is the mesh's smallest
    /// cell: a block narrower than two of them (a parapet) or a gap under one is refused.
    pub fn check(
        &self,
        domain_length_m: f64,
        domain_height_m: f64,
        min_cell_m: f64,
    ) -> Result<(), BlockError> {
        let err = |index: usize, rule: String| Err(BlockError { index, rule });
        if self.blocks.is_empty() {
            return err(0, "the building has no block".into());
        }
        for (i, b) in self.blocks.iter().enumerate() {
            let finite = [b.x0_m, b.x1_m, b.base_m, b.height_m]
                .iter()
                .all(|v| v.is_finite());
            if !finite || b.x1_m <= b.x0_m || b.height_m <= b.base_m || b.base_m < 0.0 {
                return err(
                    i,
                    format!(
                        "x0 {} m, x1 {} m, base {} m, height {} m: a block needs x0 < x1 and \
                         0 <= base < height",
                        b.x0_m, b.x1_m, b.base_m, b.height_m
                    ),
                );
            }
            if b.x0_m <= 0.0 || b.x1_m >= domain_length_m || b.height_m >= domain_height_m {
                return err(
                    i,
                    format!(
                        "[{}, {}] m x [{}, {}] m leaves the domain (0, {domain_length_m}) m x \
                         [0, {domain_height_m}) m: the inlet and outlet need air before and after it",
                        b.x0_m, b.x1_m, b.base_m, b.height_m
                    ),
                );
            }
            if b.width_m() < 2.0 * min_cell_m {
                return err(
                    i,
                    format!(
                        "{:.4} m wide, thinner than two of mesh.min_cell_m ({min_cell_m} m): \
                         the mesh cannot resolve both of its faces",
                        b.width_m()
                    ),
                );
            }
            for (j, c) in self.blocks.iter().enumerate().filter(|(j, _)| *j != i) {
                let ox = overlap(b.x0_m, b.x1_m, c.x0_m, c.x1_m);
                let oz = overlap(b.base_m, b.height_m, c.base_m, c.height_m);
                if ox > 0.0 && oz > 0.0 {
                    return err(
                        i,
                        format!(
                            "overlaps geometry.block[{j}] by {ox:.4} m along the wind and \
                             {oz:.4} m in height: blocks may touch, not overlap"
                        ),
                    );
                }
                // Side by side (heights overlap) with a gap, or one above the other with a gap.
                let gap = if oz > 0.0 && ox < 0.0 {
                    Some((-ox, "along the wind"))
                } else if ox > 0.0 && oz < 0.0 {
                    Some((-oz, "in height"))
                } else {
                    None
                };
                if let Some((g, dir)) = gap.filter(|(g, _)| *g < min_cell_m) {
                    return err(
                        i,
                        format!(
                            "a gap of {g:.4} m {dir} to geometry.block[{j}], under one \
                             mesh.min_cell_m ({min_cell_m} m): close it or widen it"
                        ),
                    );
                }
            }
        }
        // Faces and levels the mesh must both resolve: two apart by less than a cell would
        // need a cell thinner than the smallest (blocks meeting at a corner, a parapet ending
        // just short of its roof's edge).
        for (what, v) in [
            ("faces along the wind", self.faces_x()),
            ("levels", self.levels_z()),
        ] {
            if let Some(w) = v.windows(2).find(|w| w[1] - w[0] < min_cell_m) {
                let at = |x: f64| {
                    self.blocks
                        .iter()
                        .position(|b| [b.x0_m, b.x1_m, b.base_m, b.height_m].contains(&x))
                        .unwrap_or(0)
                };
                return err(
                    at(w[1]),
                    format!(
                        "its {what} {} m and {} m of geometry.block[{}] are {:.4} m apart, under \
                         one mesh.min_cell_m ({min_cell_m} m): make them one or move them apart",
                        w[1],
                        w[0],
                        at(w[0]),
                        w[1] - w[0]
                    ),
                );
            }
        }
        let surfaces = self.roof_surfaces();
        for (i, b) in self.blocks.iter().enumerate() {
            if let Some(d) = b.snow_depth_m {
                if !b.snow {
                    return err(
                        i,
                        format!("snow_depth_m = {d} m on a block without snow = true"),
                    );
                }
                if !(d.is_finite() && d > 0.0) {
                    return err(i, format!("snow_depth_m = {d} m: a depth must be > 0"));
                }
            }
            if b.snow && !surfaces.iter().any(|r| r.block == i) {
                return err(
                    i,
                    "snow = true on a block whose top other blocks cover entirely: it is not a \
                     roof"
                        .into(),
                );
            }
        }
        if !self.blocks.iter().any(|b| b.snow) {
            return err(
                0,
                "no block has snow = true: the settle needs a roof to put the bed on".into(),
            );
        }
        Ok(())
    }
}

impl Geometry {
    /// The building of this scene: its `[[geometry.block]]` entries, or the stepped roof.
    pub fn building(&self) -> Building {
        if self.block.is_empty() {
            return Building::stepped(self);
        }
        Building {
            blocks: self
                .block
                .iter()
                .map(|b| Block {
                    x0_m: b.x0_m,
                    x1_m: b.x1_m,
                    base_m: b.base_m,
                    height_m: b.height_m,
                    snow: b.snow,
                    snow_depth_m: b.snow_depth_m,
                })
                .collect(),
        }
    }

    /// The snow-covered roof surfaces, the drift roof first; for the stepped keys the lower
    /// roof with its length and the higher roof's exactly as given.
    pub fn snow_surfaces(&self) -> Vec<RoofSurface> {
        let mut v = self.building().snow_surfaces();
        if let (true, Some(l), Some(first)) = (
            self.block.is_empty(),
            self.lower_roof_length_m,
            v.first_mut(),
        ) {
            first.length_m = l;
            if let (Leeward::Step { upper_length_m, .. }, Some(u)) =
                (&mut first.leeward, self.higher_roof_length_m)
            {
                *upper_length_m = u;
            }
        }
        v
    }

    /// The drift roof: the first snow-covered roof surface (the stepped roof's lower roof).
    /// Every scene that passed its rules has one.
    pub fn drift_roof(&self) -> RoofSurface {
        self.snow_surfaces()
            .into_iter()
            .next()
            .expect("a checked scene has a snow-covered roof")
    }

    /// H [m]: the drift roof's height, the length the profile and the air lines scale by.
    pub fn roof_height_m(&self) -> f64 {
        self.drift_roof().z_m
    }
}
