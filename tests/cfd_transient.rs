//! Transient scheme on the stepped-roof mesh (min cell 0.01 m, inlet u ~ 25 m/s): stable at
//! dt = 2.5e-4 and 2.5e-3 s (cell CFL far above 1 at the top end: the implicit momentum solve),
//! mass conserved per cell, a momentum source that acts as expected.

use snowdrift::cfd::{atmospheric_solver, AtmosphericInlet, Convection, Fluid, Settings};
use snowdrift::mesh::Grid;

mod common;
use common::stepped_roof;

#[test]
fn transient_stable_on_stepped_roof_mesh() {
    let grid = stepped_roof(1.0, 0.01);
    let inlet = AtmosphericInlet::default();
    for dt in [2.5e-3, 2.5e-4] {
        let mut sv = atmospheric_solver(
            &grid,
            &inlet,
            "realizable_ke",
            Fluid::default(),
            Settings::default(),
        )
        .unwrap();
        let mut s = sv.initial_state();
        // Start from a partly converged steady precursor (an impulsive start against the
        // building gives corner overspeeds that say nothing about the scheme's stability).
        sv.settings.max_iter = 150;
        sv.solve_steady(&mut s).unwrap();
        let umax0 = s.u.iter().chain(&s.w).fold(0.0f64, |m, v| m.max(v.abs()));
        let umax_in = inlet.u(10.0);
        let t0 = std::time::Instant::now();
        let nsteps = 20;
        let mut cfl = 0.0f64;
        let mut imb = 0.0f64;
        for _ in 0..nsteps {
            let rep = sv.step(&mut s, dt).unwrap();
            cfl = cfl.max(rep.cfl);
            imb = imb.max(rep.max_cell_imbalance / (umax_in * 0.01));
        }
        let ms = 1e3 * t0.elapsed().as_secs_f64() / nsteps as f64;
        let umax = s.u.iter().chain(&s.w).fold(0.0f64, |m, v| m.max(v.abs()));
        println!(
            "dt {dt:.1e} s on {}x{} cells: max CFL {cfl:.1}, max |u| {umax:.1} m/s (precursor {umax0:.1}, inlet top {umax_in:.1}), max cell imbalance / (U 0.01 m) {imb:.1e}, {ms:.0} ms/step",
            grid.nx(), grid.nz()
        );
        assert!(umax < 1.3 * umax0, "velocity grew from {umax0} to {umax}");
        assert!(imb < 1e-6);
        if dt > 1e-3 {
            assert!(cfl > 1.0, "the large step should exceed CFL 1 (got {cfl})");
        }
        assert!(s.k.iter().all(|v| v.is_finite() && *v >= 0.0));
        // The coupled step convects k and epsilon with the steady solve's second-order scheme
        // and keeps them positive in every fluid cell.
        assert_eq!(sv.settings.turbulence_convection, Convection::VanLeer);
        let (kmin, emin) = (0..grid.solid.len())
            .filter(|&c| !grid.solid[c])
            .fold((f64::INFINITY, f64::INFINITY), |(a, b), c| {
                (a.min(s.k[c]), b.min(s.eps[c]))
            });
        println!("dt {dt:.1e} s: min k {kmin:.3e} m^2/s^2, min eps {emin:.3e} m^2/s^3");
        assert!(kmin > 1e-8 && emin > 1e-8 && emin.is_finite());
    }
}

/// The momentum source S_e - beta u [N/m^3] on the faces of one half of a slip channel: the
/// through-flow is fixed by continuity, so the source is balanced by the pressure gradient
/// dp/dx = S_e - beta u0.
#[test]
fn momentum_source_balanced_by_pressure_gradient() {
    use snowdrift::cfd::{
        BoundaryConditions, CfdSolver, InletProfile, Laminar, SideBc, Turbulence,
    };
    let grid = Grid::uniform(40, 8, 4.0, 1.0, 0.011);
    let u0 = 2.0;
    let bc = BoundaryConditions {
        west: SideBc::Inlet(InletProfile::uniform(&grid, u0, 0.0, 0.0)),
        east: SideBc::Outlet { pressure_pa: 0.0 },
        south: SideBc::Symmetry,
        north: SideBc::Symmetry,
    };
    let fluid = Fluid::default();
    let mut sv = CfdSolver::new(
        grid.clone(),
        bc,
        fluid,
        Turbulence::Laminar(Laminar),
        Settings::default(),
    )
    .unwrap();
    sv.settings.tol = 1e-10;
    let mut s = sv.initial_state();
    // The source acts on the x-faces of cell column 20..40 only; mass forces the through-flow to
    // stay u0, so the drag is balanced by a pressure drop: dp/dx = -beta u0 (steady).
    let beta = 3.0; // kg/(m^3 s)
    let explicit = 0.5; // N/m^3
    for k in 0..grid.nz() {
        for i in 20..=40 {
            let r = s.iu(i, k);
            s.source.u_beta[r] = beta;
            s.source.u_explicit[r] = explicit;
        }
    }
    let rep = sv.solve_steady(&mut s).unwrap();
    assert!(rep.converged);
    // Pressure gradient between cell centres 25 and 35 against -(beta u0 - explicit).
    let k = 4;
    let dpdx = (s.p[grid.idx(35, k)] - s.p[grid.idx(25, k)]) / (grid.xc(35) - grid.xc(25));
    let want = -(beta * u0 - explicit);
    println!("drag source: dp/dx = {dpdx:.6} Pa/m (expected {want:.6})");
    assert!((dpdx / want - 1.0).abs() < 1e-6);
}

/// A non-finite source is reported as an error naming the stage, step and quantity.
#[test]
fn non_finite_values_are_reported() {
    let grid = Grid::uniform(20, 10, 2.0, 1.0, 0.011);
    let inlet = AtmosphericInlet::default();
    let mut sv = atmospheric_solver(
        &grid,
        &inlet,
        "standard_ke",
        Fluid::default(),
        Settings::default(),
    )
    .unwrap();
    let mut s = sv.initial_state();
    let r = s.iu(5, 5);
    s.source.u_explicit[r] = f64::NAN;
    let e = sv.step(&mut s, 1e-3).unwrap_err();
    let msg = e.to_string();
    println!("{msg}");
    assert!(
        msg.contains("transient") && msg.contains("iteration 1") && msg.contains(" u "),
        "{msg}"
    );
}
