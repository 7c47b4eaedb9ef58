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

use snowdrift::cfd::{
    BoundaryConditions, CfdSolver, FlowState, Fluid, Settings, SideBc, Turbulence,
    TurbulenceModulation,
};
use snowdrift::mesh::Grid;

fn uniform(n: usize, len: f64) -> Vec<f64> {
    (0..=n).map(|i| len * i as f64 / n as f64).collect()
}

/// A closed, slip-walled box at rest; k = 1 m^2/s^2, eps = 1 m^2/s^3, and the drag coefficient
/// beta [kg/(m^3 s)] on every face.
fn still_box(model: &str, modulation: &str, beta: f64) -> (CfdSolver, FlowState) {
    let grid = Grid::new(uniform(8, 1.0), uniform(6, 0.75), 0.011);
    let bc = BoundaryConditions {
        west: SideBc::Symmetry,
        east: SideBc::Symmetry,
        south: SideBc::Symmetry,
        north: SideBc::Symmetry,
    };
    let settings = Settings {
        modulation: TurbulenceModulation::from_name(modulation).unwrap(),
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
    let (mut sv, mut s) = still_box(model, modulation, beta);
    for _ in 0..steps {
        sv.step(&mut s, dt).unwrap();
    }
    let c = 3 + 8 * 2; // an interior cell; the field stays uniform
    (s.k[c], s.eps[c])
}

#[test]
fn drag_sink_scales_homogeneous_decay_by_exp_minus_st() {
    let rho = Fluid::default().rho;
    let s_rate = 100.0; // 1/s, against the decay's own eps / k of 1 /s
    let beta = 0.5 * s_rate * rho;
    let (dt, steps) = (1e-4, 100);
    let t = dt * steps as f64;
    let expected = (-s_rate * t).exp();
    for model in ["standard_ke", "k_omega_sst"] {
        let (k0, e0) = decay(model, "none", beta, dt, steps);
        let (k1, e1) = decay(model, "drag_sink", beta, dt, steps);
        let (rk, re) = (k1 / k0, e1 / e0);
        println!("{model}: k ratio {rk:.5}, eps ratio {re:.5}, e^(-st) {expected:.5}");
        // Backward Euler's error per step is about (s dt)^2 / 2, 0.5 % over the run.
        assert!(
            (rk / expected - 1.0).abs() < 0.01,
            "{model}: k ratio {rk} against e^(-st) {expected}"
        );
        assert!(
            (re / expected - 1.0).abs() < 0.01,
            "{model}: eps ratio {re} against e^(-st) {expected}"
        );
        // The decay itself went on in both runs (the check above compares like with like).
        assert!(k0 < 1.0 && k0 > 0.95, "{model}: k without the sink {k0}");
    }
}

#[test]
fn no_modulation_ignores_the_drag_coefficient() {
    let (k0, e0) = decay("standard_ke", "none", 0.0, 1e-4, 20);
    let (k1, e1) = decay("standard_ke", "none", 500.0, 1e-4, 20);
    assert_eq!((k0, e0), (k1, e1));
}
