//! The no-snow air stage helpers (lib/stages/air.rs) against exact values: the run.py sampling
//! rule, the bubble and vortex figures of a known line, the drag on the building from known
//! pressure and shear, the steady criterion of issue 4 on series with a known answer, and the
//! OpenFOAM results keyed to the scene's mesh.

use snowdrift::cfd::turbulence::wall::shear_coefficient;
use snowdrift::cfd::FlowState;
use snowdrift::mesh::{self, Grid};
use snowdrift::scene::Scene;
use snowdrift::stages::air::{
    building_drag, find_peer, line_sample, profile_difference, roof_figures, window_spread,
    CellSampler, MonitorSample, RoofFrame, SteadyMonitor,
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

/// A sample with steady zone figures (bubble to x/H 0.36, vortex -0.066) and the given drag
/// and min u/U0.
fn sample(drag: f64, min_u: f64) -> MonitorSample {
    MonitorSample {
        drag_n_per_m: drag,
        min_u,
        reattachment_xh: Some(0.36),
        vortex_min_u: -0.066,
    }
}

#[test]
fn steady_criterion_on_known_series() {
    assert_eq!(window_spread(&[1.0, 2.0, 3.0, 4.0], 0.5, 1e-30), 0.25);
    // Absent throughout the window (no reattachment): steady; appearing in it: not.
    assert_eq!(window_spread(&[0.3, f64::NAN, f64::NAN], 0.5, 0.05), 0.0);
    assert_eq!(
        window_spread(&[f64::NAN, 0.3, 0.3], 1.0, 0.05),
        f64::INFINITY
    );
    // Constant: the spreads pass from iteration 100 on; the verdict comes once they have held
    // for the last 20 %: n - 100 + 1 >= ceil(0.2 n), n = 124.
    let mut m = SteadyMonitor::default();
    for n in 0..300 {
        m.push(sample(1000.0, -0.05), n as f64);
    }
    assert_eq!(m.steady_since, Some(100));
    assert_eq!(m.converged_at, Some(124));
    // Linear drift of 0.1 % per iteration: never steady.
    let mut m = SteadyMonitor::default();
    for n in 0..5000 {
        m.push(sample(1000.0 + n as f64, -0.05), n as f64);
    }
    assert_eq!(m.converged_at, None);
    // A 1 % jump at iteration 1001: the spreads pass again once the window (ceil(0.1 n)
    // iterations) holds only post-jump values, n - ceil(0.1 n) + 1 >= 1001, i.e. n = 1112, and
    // the verdict returns when that has held for 20 %: n - 1112 + 1 >= ceil(0.2 n), n = 1389.
    let mut m = SteadyMonitor::default();
    let mut again = None;
    for n in 1..=2000 {
        let d = if n <= 1000 { 1000.0 } else { 1010.0 };
        if m.push(sample(d, -0.05), n as f64) && n > 1000 && again.is_none() {
            again = Some(n);
        }
    }
    println!("steady again after the jump at iteration {again:?} (expected 1389)");
    assert_eq!(again, Some(1389));
    // min u/U0 near zero is measured against the floor of 0.01: a wobble of 4e-5 passes.
    let mut m = SteadyMonitor::default();
    for n in 0..200 {
        m.push(sample(1000.0, 1e-4 + 4e-5 * (n % 2) as f64), n as f64);
    }
    assert_eq!(m.converged_at, Some(124));
    assert_eq!(m.seconds_to_converge(), Some(123.0));
}

/// Drag and min u/U0 settled from iteration 1939 (drifting 1 % per iteration before), the
/// leading-edge bubble still growing, x_r = 0.363 - 0.022 exp(-(n - 1939)/384) (x/H 0.341 at
/// 1939, 0.362 at 3126 as on the Case 1 mesh). With the zones settled the spreads pass from
/// n - ceil(0.1 n) + 1 >= 1939, n = 2154, and the verdict comes at 2692 (held for 20 %); the
/// growing bubble must hold it back until its own spread is below 0.5 %,
/// 0.1 n * 0.022/384 exp(-(n - 1939)/384) <= 0.005 x_r (n = 2955), and that has held (3693).
/// The vortex strength (-0.060 -> -0.066, same time scale) is checked the same way.
#[test]
fn steady_criterion_waits_for_a_growing_bubble() {
    let decay = |n: usize| (-((n as f64) - 1939.0) / 384.0).exp();
    let xr = |n: usize| 0.363 - 0.022 * decay(n);
    let run = |grow_bubble: bool, grow_vortex: bool| {
        let mut m = SteadyMonitor::default();
        for n in 1..=4000usize {
            let drag = 633.7 * 1.01f64.powi(1939usize.saturating_sub(n) as i32);
            let mut s = sample(drag, -0.010);
            // Before 1939 the zones drift too (linearly, at the rate they have at 1939).
            let d = decay(n.max(1939)) - 1939usize.saturating_sub(n) as f64 / 384.0;
            if grow_bubble {
                s.reattachment_xh = Some((0.363 - 0.022 * d).max(0.1));
            }
            if grow_vortex {
                s.vortex_min_u = -0.066 + 0.006 * d;
            }
            m.push(s, n as f64);
        }
        m.converged_at
    };
    let settled = run(false, false);
    let bubble = run(true, false);
    let vortex = run(false, true);
    println!(
        "steady at: settled zones {settled:?} (2692), growing bubble {bubble:?} (3693), growing vortex {vortex:?} (3930)"
    );
    assert_eq!(settled, Some(2692));
    assert_eq!(bubble, Some(3693));
    // At the verdict the bubble is within 0.3 % of its final length; at 1939 it was 6 % short.
    assert!((xr(3693) - 0.363).abs() / 0.363 < 0.003);
    assert_eq!(vortex, Some(3930));
}

/// The reattachment history measured on the Case 1 mesh (realizable, van Leer k/eps; x/H every
/// 50 iterations): the bubble shrinks to 0.339 near iteration 1680 and grows again to 0.362
/// by 3118. At the turning point all spreads pass (from 1684, drag settled at 1000), but they
/// do not hold for 20 % of the run, so no verdict; once the bubble stops (held at 0.3623 from
/// 3119) the verdict comes at 4118.
#[test]
fn steady_criterion_is_not_fooled_by_a_turning_point() {
    const XR: [(usize, f64); 44] = [
        (1000, 0.3963),
        (1050, 0.3848),
        (1100, 0.375),
        (1150, 0.367),
        (1200, 0.3604),
        (1250, 0.3551),
        (1300, 0.3508),
        (1350, 0.3474),
        (1400, 0.3448),
        (1450, 0.3428),
        (1500, 0.3413),
        (1550, 0.3403),
        (1600, 0.3397),
        (1650, 0.3393),
        (1700, 0.3393),
        (1750, 0.3395),
        (1800, 0.3399),
        (1850, 0.3404),
        (1900, 0.3411),
        (1950, 0.3419),
        (2000, 0.3427),
        (2050, 0.3436),
        (2100, 0.3446),
        (2150, 0.3456),
        (2200, 0.3466),
        (2250, 0.3477),
        (2300, 0.3487),
        (2350, 0.3498),
        (2400, 0.3508),
        (2450, 0.3518),
        (2500, 0.3528),
        (2550, 0.3538),
        (2600, 0.3548),
        (2650, 0.3557),
        (2700, 0.3565),
        (2750, 0.3574),
        (2800, 0.3582),
        (2850, 0.3589),
        (2900, 0.3596),
        (2950, 0.3603),
        (3000, 0.3609),
        (3050, 0.3616),
        (3100, 0.3621),
        (3118, 0.3623),
    ];
    let xr = |n: usize| -> f64 {
        if n <= XR[0].0 {
            return XR[0].1;
        }
        if n >= XR[43].0 {
            return XR[43].1;
        }
        let j = XR.partition_point(|p| p.0 < n);
        let ((a, ya), (b, yb)) = (XR[j - 1], XR[j]);
        ya + (yb - ya) * (n - a) as f64 / (b - a) as f64
    };
    let mut m = SteadyMonitor::default();
    let mut spreads_passed_at = None;
    for n in 1..=5000usize {
        let mut s = sample(
            633.7 * 1.01f64.powi(1000usize.saturating_sub(n) as i32),
            -0.010,
        );
        s.reattachment_xh = Some(xr(n));
        m.push(s, n as f64);
        if m.steady_since.is_some() && spreads_passed_at.is_none() {
            spreads_passed_at = Some(n);
        }
        if n == 3118 {
            println!(
                "measured bubble: spreads first pass at {spreads_passed_at:?} (x/H {:.4}), verdict by 3118: {:?}",
                xr(spreads_passed_at.unwrap_or(1)),
                m.converged_at
            );
            assert_eq!(spreads_passed_at, Some(1684));
            assert_eq!(m.converged_at, None);
        }
    }
    println!(
        "bubble held at 0.3623 from 3119: verdict at {:?} (4118)",
        m.converged_at
    );
    assert_eq!(m.converged_at, Some(4118));
}

#[test]
fn monitored_figures_of_a_known_line() {
    // u/U0 = (x/H - 0.4)(x/H - 2.8) * -1 on 601 points over x/H 0..3: bubble to 0.4, vortex
    // min at the wall -(2.6)(0.2) = -0.52, reversed from 2.8; the line's min is at x/H = 0,
    // -(0.4)(2.8) = -1.12.
    let xh: Vec<f64> = (0..=600).map(|j| 3.0 * j as f64 / 600.0).collect();
    let u: Vec<f64> = xh.iter().map(|x| -(x - 0.4) * (x - 2.8)).collect();
    let s = line_sample(&xh, &u, 3.0, 500.0);
    println!("{s:?}");
    assert!((s.reattachment_xh.unwrap() - 0.4).abs() < 1e-9);
    assert!((s.vortex_min_u + 0.52).abs() < 1e-12);
    assert!((s.min_u + 1.12).abs() < 1e-12);
    assert_eq!(s.drag_n_per_m, 500.0);
    // Reversed all the way to the step: no reattachment on the roof.
    let u: Vec<f64> = xh.iter().map(|x| -0.1 - 0.01 * x).collect();
    assert_eq!(line_sample(&xh, &u, 3.0, 0.0).reattachment_xh, None);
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

/// The air stage solves its models side by side on the machine's threads: each model's figures
/// are those of solving it alone, to the bit, whatever the thread count, in the models' order.
#[test]
fn models_solved_together_match_each_solved_alone() {
    use snowdrift::stages::air::compare_models;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let ls = Scene::load(root.join("pipelines/quick.toml")).unwrap();
    let grid = mesh::build_stepped_roof(&ls.scene);
    let peers = root.join("benches/peers/openfoam/results");
    let out = root.join("target/test-out/stage_air_together");
    let models: Vec<String> = ["standard_ke", "k_omega_sst"].map(String::from).to_vec();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let together = pool
        .install(|| compare_models(&ls, &grid, &models, &peers, &out.join("both"), true, false))
        .unwrap();
    assert_eq!(
        together
            .iter()
            .map(|r| r.model.as_str())
            .collect::<Vec<_>>(),
        ["standard_ke", "k_omega_sst"]
    );
    for (m, row) in models.iter().zip(&together) {
        let alone = compare_models(
            &ls,
            &grid,
            std::slice::from_ref(m),
            &peers,
            &out.join(m),
            true,
            false,
        )
        .unwrap();
        let a = &alone[0];
        assert_eq!(a.iterations, row.iterations, "{m}");
        assert_eq!(a.steady_at, row.steady_at, "{m}");
        assert_eq!(a.drag_n_per_m.to_bits(), row.drag_n_per_m.to_bits(), "{m}");
        assert_eq!(
            a.figures.min_u_mid.to_bits(),
            row.figures.min_u_mid.to_bits(),
            "{m}"
        );
        let monitor = |d: &Path| std::fs::read_to_string(d.join(format!("monitor-{m}.csv")));
        let strip = |t: String| {
            // the last column is the wall time
            t.lines()
                .map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a).to_string())
                .collect::<Vec<_>>()
        };
        assert_eq!(
            strip(monitor(&out.join("both")).unwrap()),
            strip(monitor(&out.join(m)).unwrap()),
            "{m}"
        );
    }
}
