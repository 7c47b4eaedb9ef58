//! Turbulent backward-facing step (Driver & Seegmiller 1985): Re_H = 36000, expansion ratio
//! 1.125 (channel 8H above the step, 9H behind it). Reduced 2D case: inlet 4H upstream with a
//! 1/7-power boundary layer of thickness 1.5H (data/reference: delta/H = 1.5), slip top wall,
//! log-law wall functions, outlet 30H downstream. Reattachment x_r/H from the sign change of the
//! floor shear, reference 6.26 +- 0.10.

use snowdrift::cfd::{
    BoundaryConditions, CfdSolver, Fluid, InletProfile, Settings, SideBc, Turbulence,
};
use snowdrift::mesh::Grid;
use snowdrift::validation::ladder::{record, Rung};

mod common;
use common::{graded, join};

/// Reattachment length x_r/H for a turbulence model, on a grid refined by `f`.
pub fn reattachment(model: &str, f: f64) -> (f64, usize, f64) {
    reattachment_with(
        model,
        f,
        Settings {
            tol: 2e-6,
            max_iter: 4000,
            ..Settings::default()
        },
    )
}

pub fn reattachment_with(model: &str, f: f64, settings: Settings) -> (f64, usize, f64) {
    let (h, u0, re) = (1.0, 1.0, 36000.0);
    let n = |c: f64| ((c * f).round() as usize).max(4);
    let xf = join(&[
        graded(-4.0, 0.0, n(16.0), 0.05 / f, true),
        graded(0.0, 12.0, n(60.0), 0.05 / f, false),
        graded(12.0, 30.0, n(20.0), 0.4 / f, false),
    ]);
    let zf = join(&[
        graded(0.0, 0.5, n(9.0), 0.04 / f, false),
        graded(0.5, 1.0, n(9.0), 0.04 / f, true),
        graded(1.0, 9.0, n(36.0), 0.04 / f, false),
    ]);
    let mut grid = Grid::new(xf, zf, 1.0);
    grid.mark_solid_box(-10.0, 0.0, -1.0, 1.0);
    let nu = u0 * h / re;
    let delta = 1.5 * h;
    // Inlet boundary layer: 1/7 power law; k from u_tau (Cf ~ 0.003) falling to a 1% free-stream
    // intensity at delta; eps = C_mu^(3/4) k^(3/2) / l with l = min(kappa y, 0.09 delta).
    let utau = u0 * (0.003f64 / 2.0).sqrt();
    let inlet = InletProfile::from_fn(&grid, |z| {
        let y = (z - h).max(1e-6);
        let u = if y < delta {
            u0 * (y / delta).powf(1.0 / 7.0)
        } else {
            u0
        };
        let kf = 1.5 * (0.01 * u0).powi(2);
        let k = if y < delta {
            kf + utau * utau / 0.3 * (1.0 - y / delta)
        } else {
            kf
        };
        let l = (0.41 * y).min(0.09 * delta);
        (u, k, 0.09f64.powf(0.75) * k.powf(1.5) / l)
    });
    let bc = BoundaryConditions {
        west: SideBc::Inlet(inlet),
        east: SideBc::Outlet { pressure_pa: 0.0 },
        south: SideBc::wall(),
        north: SideBc::Symmetry,
    };

    let mut sv = CfdSolver::new(
        grid.clone(),
        bc,
        Fluid { rho: 1.0, nu },
        Turbulence::from_name(model).unwrap(),
        settings,
    )
    .unwrap();
    let mut s = sv.initial_state();
    let rep = sv.solve_steady(&mut s).unwrap();
    let last = rep.history.last().unwrap();
    println!(
        "{model}: {}x{} cells, {} iterations, converged {}, {:.1} s, residuals mass {:.1e} u {:.1e} w {:.1e} k {:.1e} eps {:.1e}",
        grid.nx(), grid.nz(), rep.iterations, rep.converged, rep.seconds, last.mass, last.u, last.w, last.k, last.eps
    );
    assert!(rep.converged, "{model}: not converged");
    // Floor (z = 0) shear sign from the first cell row: last change from u < 0 to u >= 0
    // downstream of the step.
    let mut xr = f64::NAN;
    let mut prev: Option<(f64, f64)> = None;
    for i in 0..=grid.nx() {
        let x = grid.xf[i];
        if x <= 0.0 {
            continue;
        }
        let u = s.u[s.iu(i, 0)];
        if let Some((xp, up)) = prev {
            if up < 0.0 && u >= 0.0 {
                xr = xp + (x - xp) * (-up) / (u - up);
            }
        }
        prev = Some((x, u));
    }
    (xr / h, rep.iterations, rep.seconds)
}

/// Realizable k-epsilon with first-order k/epsilon on this grid: with the (default) van Leer
/// k/epsilon its residuals stall near 1e-3 (mass 9e-4, k 1e-2 after 4000 iterations), a limit
/// cycle of the limited correction in the shear layer behind the step; standard and
/// Kato-Launder converge with van Leer (`bfs_reattachment_other_models`).
#[test]
fn bfs_reattachment_realizable_ke() {
    let (xr, _, _) = reattachment_with(
        "realizable_ke",
        1.0,
        Settings {
            tol: 2e-6,
            max_iter: 4000,
            turbulence_convection: snowdrift::cfd::Convection::Upwind,
            ..Settings::default()
        },
    );
    println!("realizable_ke (upwind k/eps): x_r/H = {xr:.2} (Driver & Seegmiller 6.26 +- 0.10; accepted 4.8-6.8)");
    let _ = record(&Rung::new(
        2,
        "cfd_bfs::bfs_reattachment_realizable_ke",
        "backward-facing step x_r/H, realizable k-epsilon",
        xr,
        5.8,
        1.0,
        "Driver & Seegmiller 1985: 6.26; accepted 4.8-6.8",
    ));
    assert!((4.8..=6.8).contains(&xr), "x_r/H = {xr}");
}

#[test]
fn bfs_reattachment_other_models() {
    for model in ["standard_ke", "kato_launder"] {
        let (xr, _, _) = reattachment(model, 1.0);
        println!("{model} (van Leer k/eps): x_r/H = {xr:.2} (reference 6.26; k-epsilon models give about 5.2-6.3)");
        assert!((4.8..=6.8).contains(&xr), "{model}: x_r/H = {xr}");
    }
}

/// Finer grid (1.6x each way) for the grid-sensitivity figure; long, run with --ignored.
#[test]
#[ignore]
fn bfs_reattachment_fine_grid() {
    for model in ["realizable_ke", "standard_ke", "kato_launder"] {
        let settings = Settings {
            tol: 1e-5,
            max_iter: 8000,
            relax_u: 0.6,
            relax_turb: 0.6,
            ..Settings::default()
        };
        let (xr, it, sec) = reattachment_with(model, 1.6, settings);
        println!("fine grid {model}: x_r/H = {xr:.2} ({it} iterations, {sec:.1} s)");
        assert!(xr.is_finite());
    }
}

/// k-omega SST on the same grid and inlet. Menter (1994, AIAA J. 32(8), Fig. 11) finds SST's
/// reattachment close to Driver & Seegmiller's 6.26 H where k-epsilon falls short; accepted
/// here within 10 % of 6.26.
#[test]
fn bfs_reattachment_k_omega_sst() {
    let (xr, it, sec) = reattachment("k_omega_sst", 1.0);
    println!("k_omega_sst (van Leer k/omega): x_r/H = {xr:.2} ({it} iterations, {sec:.1} s; Driver & Seegmiller 6.26, accepted 5.63-6.89)");
    assert!((5.63..=6.89).contains(&xr), "x_r/H = {xr}");
}
