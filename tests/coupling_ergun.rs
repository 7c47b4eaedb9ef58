//! Gidaspow's law against Ergun's pressure drop through a fixed bed (docs/design.md §4 rung 3).
//!
//! FCC beds of 3 mm spheres at alpha_F = 0.4, 0.5, 0.6 fill a slab of cells 2a wide (a the FCC
//! cube edge, so the lattice is commensurate with the grid), at rest, in air with a uniform
//! interstitial velocity u_F = U / alpha_F (superficial U = 0.5 m/s). With the -alpha_F grad p of
//! Eq. (3), the air's momentum balance in the bed is alpha_F |dp/dx| V = sum F_drag, so the
//! predicted pressure gradient is sum F_drag / sum(alpha_F V_cell); it must equal Ergun's
//! 150 mu (1-a)^2 U / (a^3 d^2) + 1.75 (1-a) rho U^2 / (a^3 d) — exactly on the lattice (the law's
//! definition) and within 10 % on a jittered lattice (alpha_F then seen through the kernel). With
//! the pressure gradient imposed at Ergun's value, the total fluid force on the particles (drag +
//! pressure-gradient force) per bed volume equals |dp/dx| the same way.
//!
//! `ergun_pressure_drop_through_the_air_solver` then runs the real air solver (lib/cfd, laminar,
//! alpha_F in its equations, the coupling's face sources in its momentum slot) through a channel
//! holding a frozen jittered FCC block, and compares the computed pressure drop with Ergun's
//! equation (Ergun 1952, "Fluid flow through packed columns", Chem. Eng. Prog. 48(2), 89-94):
//! dp/L = 150 mu (1-eps)^2 U / (eps^3 d^2) + 1.75 rho (1-eps) U^2 / (eps^3 d).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use snowdrift::coupling::{
    Coupler, CouplingConfig, DragModel, EdgeRules, FluidProps, ParticleState,
};
use snowdrift::mesh::Grid;
use snowdrift::validation::ladder::{record, Rung};
use std::f64::consts::PI;

const D: f64 = 3.0e-3;
const U_SUP: f64 = 0.5;
const AIR: FluidProps = FluidProps {
    rho: 1.225,
    mu: 1.79e-5,
};

fn ergun(a: f64) -> f64 {
    ergun_at(a, U_SUP)
}

/// Ergun (1952): pressure gradient [Pa/m] through a bed of porosity `a` at superficial `u` [m/s].
fn ergun_at(a: f64, u: f64) -> f64 {
    150.0 * AIR.mu * (1.0 - a).powi(2) * u / (a.powi(3) * D * D)
        + 1.75 * (1.0 - a) * AIR.rho * u * u / (a.powi(3) * D)
}

struct Bed {
    grid: Grid,
    x: Vec<f64>,
    z: Vec<f64>,
    r: Vec<f64>,
}

/// FCC bed of solid fraction 1 - alpha over 16 x 2 x 8 cubes. The lattice bed lies on cells of
/// 2a; the jittered one on cells of 16a/7 x 8a/3, which do not fit the lattice, so that the cells'
/// alpha_F scatter and each particle sees its own.
fn bed(alpha: f64, jitter: bool, seed: u64) -> Bed {
    let a = (4.0 * PI * D.powi(3) / (6.0 * (1.0 - alpha))).cbrt();
    let (ncx, ncy, ncz) = (16, 2, 8);
    let (gx, gz) = if jitter { (7, 3) } else { (ncx / 2, ncz / 2) };
    let grid = Grid::uniform(gx, gz, ncx as f64 * a, ncz as f64 * a, ncy as f64 * a);
    let gap = a / 2f64.sqrt() - D; // nearest-neighbour clearance
    assert!(gap > 0.0);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let basis = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.0],
        [0.5, 0.0, 0.5],
        [0.0, 0.5, 0.5],
    ];
    let (mut x, mut z, mut r) = (vec![], vec![], vec![]);
    for iz in 0..ncz {
        for _iy in 0..ncy {
            for ix in 0..ncx {
                for b in &basis {
                    let (mut px, mut pz) =
                        ((ix as f64 + b[0] + 0.25) * a, (iz as f64 + b[2] + 0.25) * a);
                    if jitter {
                        // displacement below half the clearance: no overlap
                        let t = rng.random_range(0.0..2.0 * PI);
                        let s = 0.49 * gap * rng.random_range(0.0f64..1.0).sqrt();
                        px += s * t.cos();
                        pz += s * t.sin();
                    }
                    x.push(px);
                    z.push(pz);
                    r.push(0.5 * D);
                }
            }
        }
    }
    Bed { grid, x, z, r }
}

/// (predicted |dp/dx| from the air balance, total particle force per bed volume, mean alpha_F,
/// spread max - min of the cells' alpha_F)
fn measure(b: &Bed, drag: &str, alpha: f64) -> (f64, f64, f64, f64) {
    let g = &b.grid;
    let mut cp = Coupler::new(CouplingConfig {
        drag: DragModel::from_name(drag).unwrap(),
        fluid: AIR,
        gravity: [0.0, 0.0],
        alpha_min: 0.1,
        // a uniform superficial velocity through the whole bed: no wall at the ground
        velocity_edges: EdgeRules::GRADIENT,
        ..Default::default()
    });
    cp.update_void_fraction(g, &b.x, &b.z, &b.r).unwrap();
    let u = vec![U_SUP / alpha; (g.nx() + 1) * g.nz()];
    let w = vec![0.0; g.nx() * (g.nz() + 1)];
    let dpdx = -ergun(alpha);
    let p: Vec<f64> = (0..g.n_cells()).map(|c| dpdx * g.xc(c % g.nx())).collect();
    cp.update_pressure_gradient(g, &p).unwrap();
    let zero = vec![0.0; b.x.len()];
    let st = ParticleState {
        x: &b.x,
        z: &b.z,
        radius: &b.r,
        v: [&zero, &zero, &zero],
    };
    cp.particle_forces(g, &u, &w, &st, None).unwrap();
    let drag_sum: f64 = cp.forces.drag[0].iter().sum();
    let total: f64 = (0..b.x.len()).map(|p| cp.forces.total(p)[0]).sum();
    let v_bed = g.xf.last().unwrap() * g.zf.last().unwrap() * g.span_m;
    let mut af_v = 0.0;
    for k in 0..g.nz() {
        for i in 0..g.nx() {
            af_v += cp.void_fraction.alpha_f[g.idx(i, k)] * g.volume(i, k);
        }
    }
    let af = &cp.void_fraction.alpha_f;
    let spread =
        af.iter().cloned().fold(f64::MIN, f64::max) - af.iter().cloned().fold(f64::MAX, f64::min);
    (drag_sum / af_v, total / v_bed, af_v / v_bed, spread)
}

#[test]
fn gidaspow_reproduces_ergun() {
    for &alpha in &[0.4, 0.5, 0.6] {
        let e = ergun(alpha);
        // lattice: every cell holds exactly 1 - alpha, the law is Ergun by definition
        let lat = bed(alpha, false, 0);
        let (g_lat, t_lat, a_lat, s_lat) = measure(&lat, "gidaspow", alpha);
        // jittered lattice
        let jit = bed(alpha, true, 42);
        let (g_jit, t_jit, a_jit, s_jit) = measure(&jit, "gidaspow", alpha);
        let (g_zhao, ..) = measure(&lat, "zhao2016", alpha);
        let (g_df, ..) = measure(&lat, "di_felice", alpha);
        println!(
            "alpha_F {alpha}: Ergun {e:.2} Pa/m; gidaspow lattice {g_lat:.2} (alpha {a_lat:.6}), \
             jittered {g_jit:.2} ({:+.2} %, alpha {a_jit:.4}, cell spread {s_jit:.3}); total force/volume {t_lat:.2}, {t_jit:.2}; \
             zhao2016 {g_zhao:.2} ({:.3} x Ergun), di_felice {g_df:.2} ({:.3} x Ergun)",
            100.0 * (g_jit / e - 1.0),
            g_zhao / e,
            g_df / e
        );
        assert!((a_lat - alpha).abs() < 1e-9, "lattice alpha {a_lat}");
        assert!(s_lat < 1e-9, "lattice cells differ: {s_lat}");
        assert!((g_lat / e - 1.0).abs() < 1e-6, "lattice {g_lat} vs {e}");
        assert!(
            (t_lat / e - 1.0).abs() < 1e-6,
            "lattice total {t_lat} vs {e}"
        );
        // the brief asks 10 %; measured 0.02 %, so hold it to 2 %
        assert!((g_jit / e - 1.0).abs() < 0.02, "jittered {g_jit} vs {e}");
        assert!(
            (t_jit / e - 1.0).abs() < 0.02,
            "jittered total {t_jit} vs {e}"
        );
        // the paper's single-particle law lets the wind through a packed bed (docs/design.md §3)
        assert!(g_zhao < 0.5 * e);
    }
}

/// A slip channel (symmetry top and bottom), uniform inflow at the superficial velocity U on the
/// west, outflow at p = 0 on the east; a frozen block of jittered FCC spheres fills the channel's
/// height over 32 lattice cubes (L = 32 a, 24 cells). The grid (4a/3 x 6a/5 cells) does not fit the
/// lattice inside the block, so the cells' alpha_F scatter and the flow is two-dimensional in the
/// bed; the block's ends lie on cell faces, as a packed column's ends would, so that the whole drop
/// measures the bed and not a bed smeared over a partly filled cell at each end. Outer
/// loop: drag at the current air velocity -> face sources (secant, semi-implicit) -> steady air
/// solve, until the pressure drop stops changing. Measured: the mean pressure gradient over the
/// bed's interior columns (a least-squares line through the column-mean pressures) and the whole
/// drop across the bed (upstream plenum minus outlet, over L). The whole drop falls short of the
/// interior gradient by what the bed's first and last cells miss: the air velocity interpolated
/// at a particle there mixes the plenum's U with the bed's U/eps, and the face between plenum and
/// bed carries the mean alpha_F of the two; over 24 cells that costs a few per cent (8 % over 12).
#[test]
fn ergun_pressure_drop_through_the_air_solver() {
    use snowdrift::cfd::{
        BoundaryConditions, CfdSolver, Fluid, InletProfile, Laminar, Settings, SideBc, Turbulence,
    };
    let t0 = std::time::Instant::now();
    let u_sup = 0.2; // m/s: Re_p = rho U d / mu = 41
    for &(alpha, seed) in &[(0.4, 7u64), (0.6, 8)] {
        let a = (4.0 * PI * D.powi(3) / (6.0 * (1.0 - alpha))).cbrt();
        let (ncx, ncy, ncz) = (32usize, 2usize, 6usize);
        let (up, down) = (8.0 * a, 16.0 * a);
        let (lx, lz) = (up + ncx as f64 * a + down, ncz as f64 * a);
        let grid = Grid::uniform(42, 5, lx, lz, ncy as f64 * a);
        let gap = a / 2f64.sqrt() - D;
        assert!(gap > 0.0);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let basis = [
            [0.0, 0.0, 0.0],
            [0.5, 0.5, 0.0],
            [0.5, 0.0, 0.5],
            [0.0, 0.5, 0.5],
        ];
        let (mut x, mut z, mut r) = (vec![], vec![], vec![]);
        for iz in 0..ncz {
            for _iy in 0..ncy {
                for ix in 0..ncx {
                    for b in &basis {
                        let t = rng.random_range(0.0..2.0 * PI);
                        let s = 0.49 * gap * rng.random_range(0.0f64..1.0).sqrt();
                        x.push(up + (ix as f64 + b[0] + 0.25) * a + s * t.cos());
                        z.push((iz as f64 + b[2] + 0.25) * a + s * t.sin());
                        r.push(0.5 * D);
                    }
                }
            }
        }
        let n = x.len();
        // the bed's porosity by construction: the spheres' volume over the block's
        let eps = 1.0 - n as f64 * PI * D.powi(3) / 6.0 / (ncx as f64 * a * lz * grid.span_m);
        assert!((eps - alpha).abs() < 1e-12);

        let mut cp = Coupler::new(CouplingConfig {
            drag: DragModel::from_name("gidaspow").unwrap(),
            fluid: AIR,
            gravity: [0.0, 0.0],
            alpha_min: 0.1,
            // slip walls: the velocity extrapolates to the edges
            velocity_edges: EdgeRules::GRADIENT,
            ..Default::default()
        });
        cp.update_void_fraction(&grid, &x, &z, &r).unwrap();
        let bc = BoundaryConditions {
            west: SideBc::Inlet(InletProfile::uniform(&grid, u_sup, 0.0, 0.0)),
            east: SideBc::Outlet { pressure_pa: 0.0 },
            south: SideBc::Symmetry,
            north: SideBc::Symmetry,
        };
        let fluid = Fluid {
            rho: AIR.rho,
            nu: AIR.mu / AIR.rho,
        };
        let mut sv = CfdSolver::new(
            grid.clone(),
            bc,
            fluid,
            Turbulence::Laminar(Laminar),
            Settings {
                tol: 1e-9,
                ..Default::default()
            },
        )
        .unwrap();
        let mut s = sv.initial_state();
        s.alpha_f.copy_from_slice(&cp.void_fraction.alpha_f);
        s.alpha_f_old.copy_from_slice(&cp.void_fraction.alpha_f);
        let zero = vec![0.0; n];
        let nx = grid.nx();
        let col_p = |s: &snowdrift::cfd::FlowState, i: usize| -> f64 {
            (0..grid.nz()).map(|k| s.p[grid.idx(i, k)]).sum::<f64>() / grid.nz() as f64
        };
        let mut drop_prev = f64::NAN;
        let mut outer = 0;
        let mut drag_sum;
        loop {
            outer += 1;
            let st = ParticleState {
                x: &x,
                z: &z,
                radius: &r,
                v: [&zero, &zero, &zero],
            };
            cp.update_pressure_gradient(&grid, &s.p).unwrap();
            cp.particle_forces(&grid, &s.u, &s.w, &st, None).unwrap();
            let ex = cp.exchange(&grid, &s.u, &s.w).unwrap();
            drag_sum = ex.particle_drag[0];
            let src = &mut s.source;
            cp.exchange.per_unit_volume(
                &grid,
                &mut src.u_explicit,
                &mut src.u_beta,
                &mut src.w_explicit,
                &mut src.w_beta,
            );
            let rep = sv.solve_steady(&mut s).unwrap();
            assert!(rep.converged, "air solve {outer} did not converge");
            let drop = col_p(&s, 0);
            if (drop / drop_prev - 1.0).abs() < 1e-7 || outer >= 40 {
                break;
            }
            drop_prev = drop;
        }
        // columns whose cells lie wholly inside the block, one column of margin at each end
        let (xb0, xb1) = (up, up + ncx as f64 * a);
        let interior: Vec<usize> = (0..nx)
            .filter(|&i| grid.xf[i] > xb0 + grid.dx(i) && grid.xf[i + 1] < xb1 - grid.dx(i))
            .collect();
        let m = interior.len() as f64;
        let (sx, sp) = interior
            .iter()
            .fold((0.0, 0.0), |(a, b), &i| (a + grid.xc(i), b + col_p(&s, i)));
        let (mx, mp) = (sx / m, sp / m);
        let (mut sxy, mut sxx) = (0.0, 0.0);
        for &i in &interior {
            sxy += (grid.xc(i) - mx) * (col_p(&s, i) - mp);
            sxx += (grid.xc(i) - mx).powi(2);
        }
        let grad = -sxy / sxx;
        let total = (col_p(&s, 0) - col_p(&s, nx - 1)) / (xb1 - xb0);
        let e = ergun_at(eps, u_sup);
        // the air's momentum balance over the whole channel: the drop times the flow area is
        // the drag on the bed
        let area = lz * grid.span_m;
        let af = &cp.void_fraction.alpha_f;
        let bed_cells: Vec<f64> = interior
            .iter()
            .flat_map(|&i| (0..grid.nz()).map(move |k| i + nx * k))
            .map(|c| af[c])
            .collect();
        let spread = bed_cells.iter().cloned().fold(f64::MIN, f64::max)
            - bed_cells.iter().cloned().fold(f64::MAX, f64::min);
        println!(
            "eps {eps:.3}, Re_p {:.1}: Ergun {e:.2} Pa/m; air solver: interior gradient {grad:.2} Pa/m ({:+.2} %), \
             whole drop / L {total:.2} Pa/m ({:+.2} %), drag on the bed / (flow area L) {:.2} Pa/m (eps Ergun {:.2}); \
             {outer} outer iterations, {} interior columns, alpha_F spread over the interior cells {spread:.3}",
            AIR.rho * u_sup * D / AIR.mu,
            100.0 * (grad / e - 1.0),
            100.0 * (total / e - 1.0),
            drag_sum / (area * (xb1 - xb0)),
            eps * e,
            interior.len()
        );
        assert!(outer < 40, "outer coupling loop did not settle");
        assert!(interior.len() >= 6);
        // the brief asks 10 %; the interior is measured within 0.2 %, so hold it to 2 %
        assert!(
            (grad / e - 1.0).abs() < 0.02,
            "interior {grad} vs Ergun {e}"
        );
        let _ = record(&Rung::new(
            3,
            "coupling_ergun::ergun_pressure_drop_through_the_air_solver",
            &format!("pressure drop / length through a fixed bed, eps = {eps} [Pa/m]"),
            total,
            e,
            0.10 * e,
            "Ergun (1952), Gidaspow drag through the air solver",
        ));
        assert!(
            (total / e - 1.0).abs() < 0.10,
            "whole drop {total} vs Ergun {e}"
        );
    }
    println!("{:.1} s", t0.elapsed().as_secs_f64());
}
