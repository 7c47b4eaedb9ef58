//! Single snow particle falling in still air with the paper's drag law (Eqs. 6-8), integrated in
//! time through the whole coupling chain (void fraction -> interpolation -> forces), against the
//! root of m g (1 - rho_F/rho_p) = F_drag(v) and the ~1.10 m/s of docs/design.md §4 rung 3.

mod common;

use common::fall::{self, D, MU_F, RHO_F};
use snowdrift::coupling::{Coupler, CouplingConfig, ParticleState};
use snowdrift::mesh::Grid;
use snowdrift::validation::ladder::{record, Rung};
use std::f64::consts::PI;

#[test]
fn terminal_velocity_zhao2016() {
    // a span of 0.011 m, so that one grain leaves alpha_F = 1 - 1.4e-5
    let v_sim = fall::coupled_fall_speed(1.0, 0.011);
    let v_root = fall::terminal_root(D);
    let re = RHO_F * D * v_root / MU_F;
    println!(
        "terminal velocity: integrated {v_sim:.5} m/s, root of Eq. (8) {v_root:.5} m/s (Re = {re:.1}), \
         docs/design.md quotes 1.10 m/s (deviation {:+.2} %)",
        100.0 * (v_root / 1.10 - 1.0)
    );
    let _ = record(&Rung::new(
        3,
        "coupling_terminal_velocity",
        "terminal velocity of a 3 mm, 30 kg/m^3 grain [m/s]",
        v_sim,
        v_root,
        0.01 * v_root,
        "root of Eq. (8) (docs/design.md: about 1.10 m/s)",
    ));
    assert!(
        (v_sim / v_root - 1.0).abs() < 0.01,
        "integrated {v_sim} vs root {v_root}"
    );
    // the integration is far better than the 1 % asked: alpha_F = 1 - 1.4e-5 is the only difference
    assert!((v_sim / v_root - 1.0).abs() < 1e-4);
    assert!(
        (v_root / 1.10 - 1.0).abs() < 0.01,
        "root {v_root} vs 1.10 m/s"
    );
}

#[test]
fn buoyancy_at_rest_is_rho_f_vp_g() {
    let grid = Grid::uniform(4, 4, 1.0, 1.0, 0.011);
    let mut c = Coupler::new(CouplingConfig::default());
    c.update_pressure_gradient(&grid, &[0.0; 16]).unwrap();
    let (x, z, r) = ([0.3], [0.6], [1.5e-3]);
    c.update_void_fraction(&grid, &x, &z, &r).unwrap();
    let st = ParticleState {
        x: &x,
        z: &z,
        radius: &r,
        v: [&[0.0], &[0.0], &[0.0]],
    };
    c.particle_forces(&grid, &[0.0; 20], &[0.0; 20], &st, None)
        .unwrap();
    let vp = 4.0 / 3.0 * PI * r[0].powi(3);
    let expect = 1.225 * vp * 9.81;
    assert!((c.forces.pressure[1][0] / expect - 1.0).abs() < 1e-14);
    assert_eq!(c.forces.pressure[0][0], 0.0);
    assert_eq!(c.forces.drag[2][0], 0.0);
}
