//! The grains' drag sink of k and epsilon (`cfd::turbulence::modulation`, "drag_sink") against
//! its analytical effect on homogeneous decaying turbulence.
//!
//! In a closed box of still air with uniform k and epsilon there is no production, convection
//! or diffusion. Standard k-epsilon then decays by dk/dt = -eps, d eps/dt = -C2 eps^2 / k. Add
//! the sink at one rate s = 2 beta / rho_F to both: k e^{-st} and eps e^{-st} solve the new
//! equations exactly (eps^2 / k scales as e^{-st}). So the run with the sink divided by the run
//! without it is e^{-st} in k and in epsilon, whatever the decay itself does. SST keeps
//! omega = eps / (beta* k), which the sink leaves alone at C_e3 = 1, so its k falls by the
//! same factor.

use snowdrift::cfd::turbulence::modulation::DragSink;
use snowdrift::cfd::{
    BoundaryConditions, CfdSolver, FlowState, Fluid, Settings, SideBc, Turbulence,
    TurbulenceModulation,
};
use snowdrift::mesh::Grid;

fn uniform(n: usize, len: f64) -> Vec<f64> {
    (0..=n).map(|i| len * i as f64 / n as f64).collect()
}

/// A closed, slip-walled box of `lx` by `lz` m at rest, 8 x 6 cells; k = 1 m^2/s^2, eps = 1
/// m^2/s^3, and the drag coefficient beta [kg/(m^3 s)] on every face.
fn still_box(model: &str, modulation: &str, beta: f64, lx: f64, lz: f64) -> (CfdSolver, FlowState) {
    let grid = Grid::new(uniform(8, lx), uniform(6, lz), 0.011);
    let bc = BoundaryConditions {
        west: SideBc::Symmetry,
        east: SideBc::Symmetry,
        south: SideBc::Symmetry,
        north: SideBc::Symmetry,
    };
    let settings = Settings {
        modulation: match modulation.strip_prefix("drag_sink:") {
            Some(c) => TurbulenceModulation::DragSink(DragSink {
                c_e3: c.parse().unwrap(),
            }),
            None => TurbulenceModulation::from_name(modulation).unwrap(),
        },
        ..Settings::default()
    };
    let mut sv = CfdSolver::new(
        grid,
        bc,
        Fluid::default(),
        Turbulence::from_name(model).unwrap(),
        settings,
    )
    .unwrap();
    let mut s = sv.initial_state();
    s.u.iter_mut().for_each(|v| *v = 0.0);
    s.w.iter_mut().for_each(|v| *v = 0.0);
    s.k.iter_mut().for_each(|v| *v = 1.0);
    s.eps.iter_mut().for_each(|v| *v = 1.0);
    s.source.u_beta.iter_mut().for_each(|v| *v = beta);
    s.source.w_beta.iter_mut().for_each(|v| *v = beta);
    (sv, s)
}

fn decay(model: &str, modulation: &str, beta: f64, dt: f64, steps: usize) -> (f64, f64) {
    let (mut sv, mut s) = still_box(model, modulation, beta, 1.0, 0.75);
    for _ in 0..steps {
        sv.step(&mut s, dt).unwrap();
    }
    let c = 3 + 8 * 2; // an interior cell; the field stays uniform
    (s.k[c], s.eps[c])
}

#[test]
fn drag_sink_scales_homogeneous_decay_by_exp_minus_st() {
    let (beta, dt, steps, t) = sink_run();
    let expected = (-S_RATE * t).exp();
    for model in ["standard_ke", "k_omega_sst"] {
        let (k0, e0) = decay(model, "none", beta, dt, steps);
        let (k1, e1) = decay(model, "drag_sink", beta, dt, steps);
        let (rk, re) = (k1 / k0, e1 / e0);
        println!("{model}: k ratio {rk:.5}, eps ratio {re:.5}, e^(-st) {expected:.5}");
        // Backward Euler's error per step is about (s dt)^2 / 2, 0.5 % over the run.
        assert_ratio(&format!("{model}: k ratio"), rk, expected, 0.01);
        assert_ratio(&format!("{model}: eps ratio"), re, expected, 0.01);
        // The decay itself went on in both runs (the check above compares like with like).
        assert!(k0 < 1.0 && k0 > 0.95, "{model}: k without the sink {k0}");
    }
}

/// With C_e3 != 1 epsilon's sink differs from k's: where the sink dominates the decay (s = 100
/// /s against eps / k = 1 /s) k falls as e^{-st} and epsilon as e^{-C_e3 st}. For SST this is
/// omega's own term -(C_e3 - 1) s omega, implicit above 1 and explicit below.
#[test]
fn epsilon_sink_follows_c_e3() {
    let (beta, dt, steps, t) = sink_run();
    for model in ["standard_ke", "k_omega_sst"] {
        let (k0, e0) = decay(model, "none", beta, dt, steps);
        for c in [0.8, 1.2] {
            let (k1, e1) = decay(model, &format!("drag_sink:{c}"), beta, dt, steps);
            let (rk, re) = (k1 / k0, e1 / e0);
            let (ek, ee) = ((-S_RATE * t).exp(), (-c * S_RATE * t).exp());
            println!("{model}, C_e3 {c}: k ratio {rk:.5} ({ek:.5}), eps ratio {re:.5} ({ee:.5})");
            assert_ratio(&format!("{model} {c}: k"), rk, ek, 0.015);
            assert_ratio(&format!("{model} {c}: eps"), re, ee, 0.015);
        }
    }
}

/// The sink's rate s = 2 beta / rho_F [1/s], against the decay's own eps / k of 1 /s.
const S_RATE: f64 = 100.0;

/// (beta [kg/(m^3 s)] giving [`S_RATE`], dt [s], steps, their span [s]) of the decay runs.
fn sink_run() -> (f64, f64, usize, f64) {
    let beta = 0.5 * S_RATE * Fluid::default().rho;
    let (dt, steps) = (1e-4, 100);
    (beta, dt, steps, dt * steps as f64)
}

/// `got` within the relative tolerance `tol` of `want`.
fn assert_ratio(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got / want - 1.0).abs() < tol,
        "{what} {got} against {want}"
    );
}

/// The sink of a cell is the mean of its four faces' coefficients: with beta on the four faces
/// of one cell only, that cell decays at s, the four cells sharing one face with it at s / 4 and
/// the others not at all. Cells of 1 m keep the diffusion between them negligible (nu_t / dx^2
/// about 0.1 /s against s = 100 /s), so each cell's ratio is its own e^{-st}.
#[test]
fn the_sink_of_a_cell_is_the_mean_over_its_faces() {
    let rho = Fluid::default().rho;
    let s_rate = 100.0;
    let beta = 0.5 * s_rate * rho;
    let run = |modulation: &str| {
        let (mut sv, mut s) = still_box("standard_ke", modulation, 0.0, 8.0, 6.0);
        let (nx, i, k) = (8, 3, 2);
        for f in [s.iu(i, k), s.iu(i + 1, k)] {
            s.source.u_beta[f] = beta;
        }
        for f in [s.iw(i, k), s.iw(i, k + 1)] {
            s.source.w_beta[f] = beta;
        }
        for _ in 0..100 {
            sv.step(&mut s, 1e-4).unwrap();
        }
        let at = |di: i64, dk: i64| s.k[(i as i64 + di) as usize + nx * (k as i64 + dk) as usize];
        [at(0, 0), at(1, 0), at(-1, 0), at(0, 1), at(0, -1), at(3, 2)]
    };
    let (none, sink) = (run("none"), run("drag_sink"));
    let t = 1e-2;
    let expect = [
        (-s_rate * t).exp(),
        (-0.25 * s_rate * t).exp(),
        (-0.25 * s_rate * t).exp(),
        (-0.25 * s_rate * t).exp(),
        (-0.25 * s_rate * t).exp(),
        1.0,
    ];
    for (j, ((a, b), e)) in none.iter().zip(&sink).zip(expect).enumerate() {
        let r = b / a;
        assert!(
            (r / e - 1.0).abs() < 0.01,
            "cell {j}: ratio {r} against {e}"
        );
    }
}

#[test]
fn no_modulation_ignores_the_drag_coefficient() {
    let (k0, e0) = decay("standard_ke", "none", 0.0, 1e-4, 20);
    let (k1, e1) = decay("standard_ke", "none", 500.0, 1e-4, 20);
    assert_eq!((k0, e0), (k1, e1));
}
