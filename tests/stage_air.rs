//! The no-snow air stage helpers (lib/stages/air.rs) against exact values: the run.py sampling
//! rule, the bubble and vortex figures of a known line, the drag on the building from known
//! pressure and shear, the steady criterion of issue 4 on series with a known answer, and the
//! OpenFOAM results keyed to the scene's mesh.

use snowdrift::cfd::turbulence::wall::shear_coefficient;
use snowdrift::cfd::FlowState;
use snowdrift::mesh::{self, Grid};
use snowdrift::scene::Scene;
use snowdrift::stages::air::{
    building_drag, find_peer, profile_difference, roof_figures, window_spread, CellSampler,
    RoofFrame, SteadyMonitor,
};
use std::path::Path;

mod common;
use common::stepped_roof;

const H: f64 = 0.9;

fn frame() -> RoofFrame {
    RoofFrame {
        x_windward_m: 8.0,
        h_m: H,
        lower_length_m: 2.7,
        u0_m_s: 16.0,
    }
}

/// A state whose cell-centre u is f(x, z) (faces set so that their mean at each centre is
/// exact for a field linear in x).
fn state_with_u(g: &Grid, f: impl Fn(f64, f64) -> f64) -> FlowState {
    let mut s = FlowState::zeros(g.nx(), g.nz());
    for k in 0..g.nz() {
        for i in 0..=g.nx() {
            let r = s.iu(i, k);
            s.u[r] = f(g.xf[i], g.zc(k));
        }
    }
    s
}

#[test]
fn sampler_is_exact_for_linear_fields_away_from_walls() {
    let g = stepped_roof(0.5, 0.02);
    let s = state_with_u(&g, |x, z| 2.0 * x - 3.0 * z + 1.0);
    let sm = CellSampler::u(&g, &s);
    let mut worst = 0.0f64;
    for &(x, z) in &[
        (3.0, 2.5),
        (9.0, 1.3),
        (11.5, 3.0),
        (20.0, 0.4),
        (8.5, 0.95),
    ] {
        let want = 2.0 * x - 3.0 * z + 1.0;
        worst = worst.max((sm.at(x, z) - want).abs());
    }
    println!("linear field, max sampling error {worst:.2e}");
    assert!(worst < 1e-9);
    // Inside the building all four corners are solid.
    assert!(sm.at(9.0, 0.3).is_nan());
}

#[test]
fn bubble_and_vortex_figures_of_a_known_line() {
    let g = stepped_roof(0.5, 0.02);
    let f = frame();
    // u/U0 = (x/H - 0.4) * (x/H - 2.8) * -1: reversed over x/H < 0.4 and > 2.8.
    let s = state_with_u(&g, |x, _| {
        let xh = (x - 8.0) / H;
        -(xh - 0.4) * (xh - 2.8) * f.u0_m_s
    });
    let r = roof_figures(&g, &s, &f);
    let reatt = r.reattachment_xh.unwrap();
    let vstart = r.vortex_start_xh.unwrap();
    println!(
        "separated {} from {:?}, reattachment {reatt:.4} (0.4), vortex from {vstart:.4} (2.8), min {:.4} at {:.3}, mid min {:.4} mean {:.4}",
        r.separated, r.bubble_start_xh, r.vortex_min_u, r.vortex_at_xh, r.min_u_mid, r.mean_u_mid
    );
    assert!(r.separated && r.bubble_start_xh == Some(0.0));
    // Cell-centre sampling of a quadratic: the zero moves by O(dx^2).
    assert!((reatt - 0.4).abs() < 0.02, "{reatt}");
    assert!((vstart - 2.8).abs() < 0.02, "{vstart}");
    assert!((r.vortex_extent_h(3.0).unwrap() - 0.2).abs() < 0.02);
    // Minimum at the wall, x/H = 3: -(2.6)(0.2) = -0.52 (sampled at the last cell centre).
    assert!((r.vortex_min_u + 0.52).abs() < 0.04, "{}", r.vortex_min_u);
    // Over x/H 1-2.5 the (concave) parabola's minimum is at x/H = 2.5: -(2.1)(-0.3) = 0.63.
    assert!((r.min_u_mid - 0.63).abs() < 0.04, "{}", r.min_u_mid);
    assert_eq!(r.profiles.len(), 6);
}

#[test]
fn drag_from_known_pressure_and_shear() {
    let g = stepped_roof(0.5, 0.02);
    let (rho, nu) = (1.225, 1.79e-5 / 1.225);
    // Pressure p1 upwind of the building, p2 behind it, 0 above: drag = p1 * 0.9 - p2 * 1.8
    // (windward wall 0.9 m high, leeward wall 1.8 m; the step wall faces cells at p = 0).
    let (p1, p2) = (120.0, -45.0);
    let mut s = FlowState::zeros(g.nx(), g.nz());
    for k in 0..g.nz() {
        for i in 0..g.nx() {
            let x = g.xc(i);
            s.p[g.idx(i, k)] = if x < 8.0 {
                p1
            } else if x > 12.5 {
                p2
            } else {
                0.0
            };
        }
    }
    let d = building_drag(&g, &s, rho, nu, true);
    let want = p1 * 0.9 - p2 * 1.8;
    println!("pressure drag {d:.6} N/m (exact {want})");
    assert!((d - want).abs() < 1e-9 * want.abs());
    // Uniform u = 5 m/s and k = 2 over the roofs, no pressure: log-law shear on 2.7 + 1.8 m.
    let mut s = FlowState::zeros(g.nx(), g.nz());
    for k in 0..g.nz() {
        for i in 0..=g.nx() {
            let r = s.iu(i, k);
            s.u[r] = 5.0;
        }
    }
    s.k.iter_mut().for_each(|v| *v = 2.0);
    let d = building_drag(&g, &s, rho, nu, true);
    // First cells above both roofs have the same height (the grid is symmetric about each face).
    let k_roof = (0..g.nz()).find(|&k| g.zf[k] >= 0.9 - 1e-12).unwrap();
    let y = 0.5 * g.dz(k_roof);
    let want = rho * shear_coefficient(nu, y, Some(2.0)) * 5.0 * (2.7 + 1.8);
    println!("shear drag {d:.6} N/m (wall function over 4.5 m: {want:.6})");
    assert!((d - want).abs() < 1e-9 * want);
}

#[test]
fn steady_criterion_on_known_series() {
    assert_eq!(window_spread(&[1.0, 2.0, 3.0, 4.0], 0.5, 1e-30), 0.25);
    // Constant: steady at the first iteration a verdict is given.
    let mut m = SteadyMonitor::default();
    for n in 0..300 {
        m.push(1000.0, -0.05, n as f64);
    }
    assert_eq!(m.converged_at, Some(100));
    // Linear drift of 0.1 % per iteration: never steady.
    let mut m = SteadyMonitor::default();
    for n in 0..5000 {
        m.push(1000.0 + n as f64, -0.05, n as f64);
    }
    assert_eq!(m.converged_at, None);
    // A 1 % jump at iteration 1001: steady again once the window (ceil(0.1 n) iterations) holds
    // only post-jump values, n - ceil(0.1 n) + 1 >= 1001, i.e. n = 1112.
    let mut m = SteadyMonitor::default();
    let mut again = None;
    for n in 1..=2000 {
        let d = if n <= 1000 { 1000.0 } else { 1010.0 };
        if m.push(d, -0.05, n as f64) && n > 1000 && again.is_none() {
            again = Some(n);
        }
    }
    println!("steady again after the jump at iteration {again:?} (expected 1112)");
    assert_eq!(again, Some(1112));
    // min u/U0 near zero is measured against the floor of 0.01: a wobble of 4e-5 passes.
    let mut m = SteadyMonitor::default();
    for n in 0..200 {
        m.push(1000.0, 1e-4 + 4e-5 * (n % 2) as f64, n as f64);
    }
    assert_eq!(m.converged_at, Some(100));
    assert_eq!(m.seconds_to_converge(), Some(99.0));
}

#[test]
fn openfoam_results_are_keyed_to_the_scene_mesh() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let ls = Scene::load(root.join("pipelines/tsuchiya2002.toml")).unwrap();
    let grid = mesh::build_stepped_roof(&ls.scene);
    let f = RoofFrame::from_scene(&ls);
    let peers = root.join("benches/peers/openfoam/results");
    let p = find_peer(&peers, &grid, &f, "realizable_ke").expect("realizableKE for this mesh");
    println!(
        "OpenFOAM realizableKE on {}x{}: reattachment {:?}, min u/U0 1-2.5 {:.4}, {} profiles",
        grid.nx(),
        grid.nz(),
        p.reattachment_xh,
        p.min_u_mid,
        p.profiles.len()
    );
    assert!((p.reattachment_xh.unwrap() - 0.3975).abs() < 1e-3);
    assert_eq!(p.profiles.len(), 6);
    assert_eq!(profile_difference(&p.profiles[0].1, &p.profiles[0].1), 0.0);
    // No Kato-Launder in v1912, and another mesh does not match.
    assert!(find_peer(&peers, &grid, &f, "kato_launder").is_none());
    assert!(find_peer(&peers, &stepped_roof(0.5, 0.02), &f, "realizable_ke").is_none());
}
