//! Where the air solver's super-linear cost comes from (issue 8, scaling): per refinement of the
//! Case 1 mesh, time per transient step and MG-PCG iterations per step, so that a growing
//! iteration count (the preconditioner losing its grid independence) can be told from a constant
//! count at a growing cost per cell (cache). Same set-up as `benches/scaling.rs` (cfd points): `benches/shared/case1_air.rs`.
//!
//! `cargo bench --bench air_scaling_diag -- REFINE...` prints one line per refinement.

use snowdrift::cfd::pressure::{MgSettings, MultigridPcg, PressureSystem};
use snowdrift::mesh::Grid;
use std::time::Instant;

#[path = "shared/case1_air.rs"]
mod case1_air;

fn main() {
    let refines: Vec<f64> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    println!("cells,steps,s_per_cell_step,mg_pcg_iterations_per_step,p_rel_residual_last,poisson_iterations,poisson_s_per_cell_iteration,poisson_s_per_cell_solve");
    for r in refines {
        let case1_air::RefinedAir {
            grid,
            mut solver,
            mut state,
            dt_s: dt,
        } = case1_air::refined_case1_air(r);
        let cells = grid.n_cells();
        let steps = 10;
        let (mut it, mut res) = (0usize, 0.0);
        let t = Instant::now();
        for _ in 0..steps {
            let rep = solver.step(&mut state, dt).unwrap();
            it += rep.pressure.iterations;
            res = rep.pressure.rel_residual;
        }
        let s = t.elapsed().as_secs_f64();
        let (pit, per_it, per_solve) = poisson(&grid);
        println!(
            "{cells},{steps},{:.4e},{:.1},{res:.2e},{pit},{per_it:.4e},{per_solve:.4e}",
            s / (steps as f64 * cells as f64),
            it as f64 / steps as f64
        );
    }
}

/// The MG-PCG alone on the mesh's pressure Laplacian (face area / centre distance couplings, solid
/// cells inactive, fixed pressure beyond the east side), a fixed pseudo-random right-hand side,
/// to 1e-8: (iterations, seconds per cell and iteration, seconds per cell and solve).
fn poisson(g: &Grid) -> (usize, f64, f64) {
    let (ni, nk) = (g.nx(), g.nz());
    let mut sys = PressureSystem::new(ni, nk);
    let idx = |i: usize, k: usize| i + ni * k;
    for k in 0..nk {
        for i in 0..ni {
            let r = idx(i, k);
            sys.active[r] = !g.is_solid(i, k);
        }
    }
    for k in 0..nk {
        for i in 0..ni {
            let r = idx(i, k);
            if !sys.active[r] {
                sys.ap[r] = 1.0;
                continue;
            }
            if i + 1 < ni && sys.active[r + 1] {
                sys.ae[r] = g.dz(k) / (g.xc(i + 1) - g.xc(i));
            }
            if k + 1 < nk && sys.active[r + ni] {
                sys.an[r] = g.dx(i) / (g.zc(k + 1) - g.zc(k));
            }
        }
    }
    for k in 0..nk {
        for i in 0..ni {
            let r = idx(i, k);
            if !sys.active[r] {
                continue;
            }
            let mut ap = sys.ae[r] + sys.an[r];
            if i > 0 {
                ap += sys.ae[r - 1];
            }
            if k > 0 {
                ap += sys.an[r - ni];
            }
            if i + 1 == ni {
                ap += 2.0 * g.dz(k) / g.dx(i);
            }
            sys.ap[r] = ap;
        }
    }
    let mut mg = MultigridPcg::new(&sys, MgSettings::default());
    let mut state = 12345u64;
    let b: Vec<f64> = (0..ni * nk)
        .map(|r| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            if sys.active[r] {
                ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * g.dx(r % ni) * g.dz(r / ni)
            } else {
                0.0
            }
        })
        .collect();
    let mut x = vec![0.0; ni * nk];
    let t = Instant::now();
    let st = mg.solve(&b, &mut x);
    let s = t.elapsed().as_secs_f64();
    let n = (ni * nk) as f64;
    (st.iterations, s / (n * st.iterations.max(1) as f64), s / n)
}
