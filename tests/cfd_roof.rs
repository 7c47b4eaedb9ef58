//! The stepped roof without snow (docs/design.md §4 rung 2): separation at the lower-roof leading edge,
//! reattachment, the step vortex, and u/U0 over x/H = 1-2.5 at 0.05 H above the lower roof, for
//! each turbulence option. Wind tunnel (Tsuchiya et al. 2002 via the paper's Fig. 13): u/U0 down
//! to -0.4 there; OpenFOAM realizableKE on a similar mesh: about +0.1. Reported, not tuned.
//! Long: run with `cargo test --release --test cfd_roof -- --ignored --nocapture`.

use snowdrift::cfd::{atmospheric_solver, AtmosphericInlet, Fluid, Settings};
use snowdrift::mesh::Grid;

mod common;
use common::stepped_roof;

const H: f64 = 0.9;
const X_EDGE: f64 = 8.0;

/// u [m/s] at (x, z) by bilinear interpolation of the u-face values (x-faces at xf, rows at zc).
fn u_at(g: &Grid, s: &snowdrift::cfd::FlowState, x: f64, z: f64) -> f64 {
    let i = g.xf.partition_point(|&f| f <= x).clamp(1, g.nx()) - 1;
    let zc: Vec<f64> = (0..g.nz()).map(|k| g.zc(k)).collect();
    let k = zc.partition_point(|&c| c <= z).clamp(1, g.nz() - 1) - 1;
    let tx = (x - g.xf[i]) / (g.xf[i + 1] - g.xf[i]);
    let tz = ((z - zc[k]) / (zc[k + 1] - zc[k])).clamp(0.0, 1.0);
    let v = |ii: usize, kk: usize| s.u[s.iu(ii, kk)];
    (1.0 - tz) * ((1.0 - tx) * v(i, k) + tx * v(i + 1, k))
        + tz * ((1.0 - tx) * v(i, k + 1) + tx * v(i + 1, k + 1))
}

/// Zero crossings of u along a line z = const for x in [x0, x1], as x/H from the windward edge.
fn crossings(
    g: &Grid,
    s: &snowdrift::cfd::FlowState,
    z: f64,
    x0: f64,
    x1: f64,
) -> Vec<(f64, &'static str)> {
    let n = 400;
    let mut out = Vec::new();
    let mut prev = None;
    for j in 0..=n {
        let x = x0 + (x1 - x0) * j as f64 / n as f64;
        let u = u_at(g, s, x, z);
        if let Some((xp, up)) = prev {
            if (up < 0.0) != (u < 0.0) {
                let xc: f64 = xp + (x - xp) * up / (up - u);
                out.push(((xc - X_EDGE) / H, if u < 0.0 { "sep" } else { "reatt" }));
            }
        }
        prev = Some((x, u));
    }
    out
}

fn run(model: &str, scale: f64, tol: f64) {
    let grid = stepped_roof(scale, 0.01);
    let inlet = AtmosphericInlet::default();
    let settings = Settings {
        max_iter: 6000,
        tol,
        ..Settings::default()
    };
    let mut sv = atmospheric_solver(&grid, &inlet, model, Fluid::default(), settings).unwrap();
    let mut s = sv.initial_state();
    let rep = sv.solve_steady(&mut s).unwrap();
    let last = rep.history.last().unwrap();
    let u0 = inlet.u(H);
    println!(
        "{model}: {}x{} cells, {} iterations ({:.1} ms/it), converged {} (tol {tol:.0e}), residuals mass {:.1e} u {:.1e} w {:.1e} k {:.1e} eps {:.1e}",
        grid.nx(), grid.nz(), rep.iterations, 1e3 * rep.seconds / rep.iterations as f64, rep.converged,
        last.mass, last.u, last.w, last.k, last.eps
    );
    // Lines just above the lower roof (0.05 H) and above the ground behind the building.
    let z_roof = H + 0.05 * H;
    let c = crossings(&grid, &s, z_roof, X_EDGE + 0.005, 10.7 - 0.005);
    println!("{model}: u = 0 crossings at z = 0.05H over the lower roof (x/H from its windward edge): {c:?}");
    let profile: Vec<String> = (0..=6)
        .map(|j| {
            let xh = 1.0 + 0.25 * j as f64;
            format!(
                "{xh:.2}:{:+.3}",
                u_at(&grid, &s, X_EDGE + xh * H, z_roof) / u0
            )
        })
        .collect();
    let umin = (0..=60)
        .map(|j| {
            u_at(
                &grid,
                &s,
                X_EDGE + (1.0 + 1.5 * j as f64 / 60.0) * H,
                z_roof,
            ) / u0
        })
        .fold(f64::INFINITY, f64::min);
    println!("{model}: u/U0 at 0.05H above the lower roof, x/H = {} ; min over 1-2.5: {umin:+.3} (wind tunnel -0.4, OpenFOAM realizableKE ~ +0.1); U0 = {u0:.2} m/s", profile.join(" "));
    // Step vortex: reversed flow against the higher-roof wall, on the lower roof.
    let mut vmin = f64::INFINITY;
    for k in 0..grid.nz() {
        let z = grid.zc(k);
        if !(H..=2.0 * H).contains(&z) {
            continue;
        }
        for i in 0..grid.nx() {
            let x = grid.xc(i);
            if x > X_EDGE + 2.0 * H && x < 10.7 && !grid.is_solid(i, k) {
                let (uc, _) = s.cell_velocity(i, k);
                vmin = vmin.min(uc / u0);
            }
        }
    }
    println!("{model}: step vortex (x/H 2-3, z/H 1-2): min u/U0 {vmin:+.3}");
    let c = crossings(&grid, &s, 0.05 * H, 12.5 + 0.005, 30.0);
    println!("{model}: u = 0 crossings on the ground behind the building (x/H from the lower-roof edge): {c:?}");
    let c = crossings(&grid, &s, 2.0 * H + 0.05 * H, 10.7 + 0.005, 12.5 - 0.005);
    println!("{model}: u = 0 crossings at 0.05H above the higher roof: {c:?}");
    assert!(s.u.iter().all(|v| v.is_finite()));
}

#[test]
#[ignore]
fn stepped_roof_realizable_ke() {
    run("realizable_ke", 1.0, 1e-5);
}

#[test]
#[ignore]
fn stepped_roof_standard_ke() {
    run("standard_ke", 1.0, 1e-5);
}

#[test]
#[ignore]
fn stepped_roof_kato_launder() {
    run("kato_launder", 1.0, 1e-5);
}

/// Grid sensitivity: 1.6x the cells each way.
#[test]
#[ignore]
fn stepped_roof_realizable_ke_fine() {
    run("realizable_ke", 1.6, 1e-4);
}

/// The lead's entry point on a coarse version of the scene: converges at the default tolerance,
/// separates at the lower-roof leading edge and leaves a wake that reattaches on the ground.
#[test]
fn solve_steady_entry_point_on_coarse_roof() {
    let grid = stepped_roof(0.5, 0.02);
    let inlet = AtmosphericInlet::default();
    let t = std::time::Instant::now();
    // k and epsilon by van Leer, as the stages solve the roof (OpenFOAM's limitedLinear); with
    // first-order k/epsilon the coarse grid's bubble is too thin to reach 0.05 H.
    let settings = snowdrift::cfd::Settings {
        turbulence_convection: snowdrift::cfd::Convection::VanLeer,
        ..Default::default()
    };
    let (s, _) = snowdrift::cfd::solve_steady_with(
        &grid,
        &inlet,
        "realizable_ke",
        snowdrift::cfd::Fluid::default(),
        settings,
    )
    .unwrap();
    println!(
        "coarse roof {}x{}: solve_steady in {:.1} s",
        grid.nx(),
        grid.nz(),
        t.elapsed().as_secs_f64()
    );
    // In the first cell above the roof: on this coarse grid the bubble is thinner than 0.05 H.
    let roof = crossings(&grid, &s, H + 0.01, X_EDGE + 0.01, 10.7 - 0.01);
    let wake = crossings(&grid, &s, 0.05 * H, 12.5 + 0.01, 30.0);
    println!("lower roof crossings {roof:?}; ground behind the building {wake:?}");
    assert!(
        roof.first().is_some_and(|c| c.1 == "sep" && c.0 < 0.5),
        "{roof:?}"
    );
    let reatt = wake
        .iter()
        .rev()
        .find(|c| c.1 == "reatt")
        .expect("wake reattaches");
    let behind = (X_EDGE + reatt.0 * H - 12.5) / H;
    assert!(
        behind > 3.0 && behind < 20.0,
        "reattachment {behind} H behind the leeward wall"
    );
}
