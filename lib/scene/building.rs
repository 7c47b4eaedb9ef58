//! The building as a union of rectangular blocks in the x-z plane (issue 23): each block spans
//! [x0, x1] along the wind and [base, height] up from the ground (base > 0 for a canopy or an
//! overhang). The stepped roof of `[geometry]`'s seven keys is one instance: its lower roof and
//! its higher roof, the lower one snow-covered. The mesh refines at every block face, top and
//! base; the rules below keep the union unambiguous and resolvable by the mesh.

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
    /// The stepped roof of the seven `[geometry]` keys: the lower roof (snow-covered) and,
    /// right behind it, the higher roof.
    pub fn stepped(g: &Geometry) -> Self {
        let x1 = g.lower_roof_x_m + g.lower_roof_length_m;
        Building {
            blocks: vec![
                Block {
                    x0_m: g.lower_roof_x_m,
                    x1_m: x1,
                    base_m: 0.0,
                    height_m: g.lower_roof_height_m,
                    snow: true,
                },
                Block {
                    x0_m: x1,
                    x1_m: x1 + g.higher_roof_length_m,
                    base_m: 0.0,
                    height_m: g.higher_roof_height_m,
                    snow: false,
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
        Ok(())
    }
}

impl Geometry {
    /// The building of this scene.
    pub fn building(&self) -> Building {
        Building::stepped(self)
    }
}
