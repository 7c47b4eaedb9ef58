//! Issue 8: each detector of the stability map fires at a failing point and stays quiet at a
//! stable one - the DEM blow-up detector, the CFD divergence detectors (`CfdError`), and the
//! explicit-drag guard of the coupled step (`coupling::guard`).

use snowdrift::coupling::guard::DragGuard;
use snowdrift::coupling::{Coupler, CouplingConfig, FluidProps, ParticleState};
use snowdrift::dem::blowup::BlowupLimits;
use snowdrift::dem::contact::ContactModelSpec;
use snowdrift::dem::integrator::DemConfig;
use snowdrift::dem::material::MaterialTable;
use snowdrift::dem::rng::DemRng;
use snowdrift::dem::settle::boxed_bed;
use snowdrift::dem::walls::Domain;
use snowdrift::dem::World;
use snowdrift::mesh::Grid;

#[test]
fn dem_blowup_detector_fires_at_two_rayleigh_steps_and_not_at_a_twentieth() {
    // 2 T_R with cohesion: the overlap test names the step (the stability map: step 45 of a
    // 400-grain bed).
    let mut w = boxed_bed(200, 0.02, 0.011, 2.0, ContactModelSpec::default(), 5).unwrap();
    let e = w.run(5_000).unwrap_err();
    println!("at 2 T_R: {e}");
    assert!(e.step > 0 && e.step < 5_000);
    assert!(e.quantity.contains("overlap"), "{e}");
    assert!(e.to_string().contains(&format!("step {}", e.step)));
    assert!(e.value > e.limit);
    // 0.05 T_R: the same bed drops and settles for 0.05 s with the detector silent
    let mut w = boxed_bed(200, 0.02, 0.011, 0.05, ContactModelSpec::default(), 5).unwrap();
    let n = (0.05 / w.config.dt_s) as u64;
    w.run(n).unwrap();
    let (pp, _) = w.contact_counts();
    println!("at 0.05 T_R: {n} steps, {pp} pair contacts, no error");
    assert!(pp > 100);
}

const AIR: FluidProps = FluidProps {
    rho: 1.225,
    mu: 1.79e-5,
};

/// Free snow grains (3 mm, 30 kg/m^3) at rest in a uniform 2 m/s air stream on a 10 x 5 grid,
/// coupled as the coupled stage does: fluid forces from the air held over `n_sub` DEM steps of
/// 1 ms (the grains never touch, so the DEM step is free). Returns per CFD step the largest
/// grain speed and the guard's drag number, and the first error.
fn free_grains(n_sub: u32, cfd_steps: u64, guard: bool) -> (Vec<f64>, f64, Option<String>) {
    let grid = Grid::uniform(10, 5, 0.5, 0.25, 0.02);
    let u_air = 2.0;
    let u = vec![u_air; 11 * 5];
    let wv = vec![0.0; 10 * 6];
    let cfg = DemConfig {
        dt_s: 1e-3,
        gravity_m_s2: [0.0; 3],
        // wide enough that no grain leaves in the unstable runs before the detectors act
        domain: Domain {
            x_min: -1e6,
            x_max: 1e6,
            z_min: -1e6,
            z_max: 1e6,
            span_m: 0.02,
        },
        skin_m: 3e-4,
        skin_horizon_steps: 0,
        partial_rebuild_share: 0.0,
        contact: ContactModelSpec::default(),
        blowup: BlowupLimits::default(),
        implicit_damping: false,
    };
    let mut world = World::new(cfg, MaterialTable::zhao2016(), vec![], DemRng::new(1, 0)).unwrap();
    for j in 0..8 {
        let x = 0.1 + 0.04 * j as f64;
        world.add_particle([x, 0.01, 0.12], 1.5e-3, 0).unwrap();
    }
    let mut cp = Coupler::new(CouplingConfig {
        fluid: AIR,
        gravity: [0.0, 0.0],
        ..Default::default()
    });
    let g = DragGuard::default();
    let dt_cfd = 1e-3 * n_sub as f64;
    let mut vmax = vec![];
    let mut nmax = 0.0f64;
    cp.update_pressure_gradient(&grid, &vec![0.0; 50]).unwrap();
    for step in 0..cfd_steps {
        let p = &world.particles;
        let x: Vec<f64> = p.pos.iter().map(|q| q[0].rem_euclid(0.5)).collect();
        let z: Vec<f64> = p.pos.iter().map(|q| q[2].clamp(0.01, 0.24)).collect();
        let vx: Vec<f64> = p.vel.iter().map(|v| v[0]).collect();
        let vy: Vec<f64> = p.vel.iter().map(|v| v[1]).collect();
        let vz: Vec<f64> = p.vel.iter().map(|v| v[2]).collect();
        cp.update_void_fraction(&grid, &x, &z, &p.radius).unwrap();
        let ps = ParticleState {
            x: &x,
            z: &z,
            radius: &p.radius,
            v: [&vx, &vy, &vz],
        };
        cp.particle_forces(&grid, &u, &wv, &ps, None).unwrap();
        let chk = g.check(&cp.forces.beta, &world.particles.mass, dt_cfd);
        nmax = nmax.max(chk.max_number);
        if guard {
            if let Err(e) = chk.into_result(step) {
                return (vmax, nmax, Some(e.to_string()));
            }
        }
        let f = &cp.forces;
        for (i, fe) in world.particles.f_ext.iter_mut().enumerate() {
            *fe = [f.drag[0][i], f.drag[1][i], f.drag[2][i]];
        }
        for _ in 0..n_sub {
            if let Err(e) = world.step() {
                return (vmax, nmax, Some(format!("{e} (during CFD step {step})")));
            }
        }
        let v = world
            .particles
            .vel
            .iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
            .fold(0.0f64, f64::max);
        vmax.push(v);
    }
    (vmax, nmax, None)
}

#[test]
fn drag_guard_fires_above_the_explicit_drag_limit_and_not_below() {
    // The guard's number is beta dt / m exactly.
    let g = DragGuard::default();
    let c = g.check(&[1e-6, 4e-6, 2e-6], &[1e-6, 1e-6, 1e-6], 0.6);
    assert_eq!(c.particle, 1);
    assert!((c.max_number - 2.4).abs() < 1e-12);
    let e = c.into_result(7).unwrap_err();
    assert!(
        e.to_string().contains("CFD step 7") && e.to_string().contains("particle 1"),
        "{e}"
    );
    assert!(g
        .check(&[1e-6, f64::NAN], &[1e-6, 1e-6], 0.1)
        .into_result(0)
        .is_err());
    assert!(g.check(&[1e-6], &[1e-6], 1.9).into_result(0).is_ok());

    // Held drag over 10 ms (N ~ 0.12 at the start, tau_p from 0.08 s at 2 m/s slip to 0.8 s in
    // the Stokes limit): quiet, and the grains relax towards the air speed without overshoot.
    let (v, n, err) = free_grains(10, 200, true);
    println!(
        "dt_cfd 10 ms: N max {n:.3}, grain speed after 2 s {:.4} m/s (air 2 m/s)",
        v.last().unwrap()
    );
    assert!(err.is_none(), "{err:?}");
    assert!(n < 0.5);
    assert!(v.iter().all(|&s| s < 2.0));
    assert!(*v.last().unwrap() > 1.9);

    // Held over 1 s (N ~ 8 at the start): the guard names the first CFD step ...
    let (_, n, err) = free_grains(1000, 20, true);
    let err = err.expect("guard must fire");
    println!("dt_cfd 1 s, guard on: {err}");
    assert!(n > 2.0);
    assert!(
        err.contains("CFD step 0") && err.contains("drag number"),
        "{err}"
    );
    // ... and without it the slip oscillates with growing amplitude, seen later (if at all)
    // only as a speed or energy blow-up of the DEM.
    let (v, n, err) = free_grains(1000, 20, false);
    println!(
        "dt_cfd 1 s, guard off: grain speeds per CFD step {v:.3?}, N max {n:.2}, then {err:?}"
    );
    assert!(
        v[0] > 2.0 * 2.0,
        "the held drag overshoots the air speed: {v:?}"
    );
    assert!(
        err.is_some() || v.last().unwrap() > &10.0,
        "the overshoot grows: {v:?}"
    );
}

/// A laminar channel, 1 m x 0.2 m on 20 x 8 cells, uniform 1 m/s inlet, slip walls.
fn channel() -> (snowdrift::cfd::CfdSolver, snowdrift::cfd::FlowState) {
    use snowdrift::cfd::{
        BoundaryConditions, CfdSolver, Fluid, InletProfile, Laminar, Settings, SideBc, Turbulence,
    };
    let grid = Grid::uniform(20, 8, 1.0, 0.2, 0.02);
    let bc = BoundaryConditions {
        west: SideBc::Inlet(InletProfile::uniform(&grid, 1.0, 0.0, 0.0)),
        east: SideBc::Outlet { pressure_pa: 0.0 },
        south: SideBc::wall(),
        north: SideBc::Symmetry,
    };
    let mut sv = CfdSolver::new(
        grid,
        bc,
        Fluid::default(),
        Turbulence::Laminar(Laminar),
        Settings::default(),
    )
    .unwrap();
    let s = sv.initial_state();
    (sv, s)
}

#[test]
fn cfd_detectors_name_a_non_finite_source_and_a_courant_number_past_the_limit() {
    use snowdrift::cfd::error::{check_courant, MAX_COURANT};
    use snowdrift::cfd::CfdError;
    // Stable point: 0.01 s steps (cell CFL 0.2) with a finite drag-like source, 20 steps quiet.
    let (mut sv, mut s) = channel();
    s.source.u_beta.iter_mut().for_each(|b| *b = 0.5);
    for step in 0..20u64 {
        let rep = sv.step(&mut s, 0.01).unwrap();
        check_courant(rep.cfl, MAX_COURANT, step, 0.01).unwrap();
        assert!(rep.cfl < 0.5, "cfl {}", rep.cfl);
    }
    let umax = s.u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!("stable channel: 20 steps at dt 0.01 s, max u {umax:.3} m/s");
    assert!(umax.is_finite() && umax < 2.0);
    // A NaN reaching the air from the coupling (one face's explicit source): the step fails with
    // the quantity, the iteration (the transient step) and the face, before the NaN spreads.
    let face = 5 + 21 * 3;
    s.source.u_explicit[face] = f64::NAN;
    let e = sv.step(&mut s, 0.01).unwrap_err();
    println!("NaN source: {e}");
    match &e {
        CfdError::NotFinite {
            stage,
            iteration,
            quantity,
            ..
        } => {
            assert_eq!(*stage, "transient");
            assert_eq!(*iteration, 21);
            assert_eq!(*quantity, "u");
        }
        other => panic!("expected NotFinite, got {other}"),
    }
    // The Courant guard: quiet at the coupled run's CFL (~0.5), fires past MAX_COURANT and names
    // the step; the scheme itself runs on (it is implicit), so nothing else would.
    let (mut sv, mut s) = channel();
    let dt = 1.0;
    let rep = sv.step(&mut s, dt).unwrap();
    println!("dt {dt} s: cell CFL {:.1}", rep.cfl);
    assert!(rep.cfl > MAX_COURANT);
    let e = check_courant(rep.cfl, MAX_COURANT, 4, dt).unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("step 4") && e.to_string().contains("Courant"));
    assert!(check_courant(f64::NAN, MAX_COURANT, 0, dt).is_err());
    assert!(check_courant(0.5, MAX_COURANT, 0, dt).is_ok());
}
