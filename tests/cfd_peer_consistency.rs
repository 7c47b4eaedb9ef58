//! Regression tests for the two differences from OpenFOAM found on the stepped roof (issue 4):
//! nu_t was capped at 1e5 nu (the Table 2 inlet gives nu_t of 10-400 m^2/s, so the cap bound in
//! half the cells and halved k over the lower roof), and k and epsilon were convected first-order
//! upwind (OpenFOAM's case: limitedLinear; ours now van Leer TVD).

use snowdrift::cfd::{
    BoundaryConditions, CfdSolver, Convection, Fluid, InletProfile, Settings, SideBc, Turbulence,
};
use snowdrift::mesh::Grid;

fn channel(nx: usize, u0: f64, k0: f64, e0: f64, conv: Convection) -> (CfdSolver, Grid) {
    let grid = Grid::uniform(nx, 4, 4.0, 1.0, 0.011);
    let bc = BoundaryConditions {
        west: SideBc::Inlet(InletProfile::uniform(&grid, u0, k0, e0)),
        east: SideBc::Outlet { pressure_pa: 0.0 },
        south: SideBc::Symmetry,
        north: SideBc::Symmetry,
    };
    let settings = Settings {
        turbulence_convection: conv,
        max_iter: 3000,
        ..Settings::default()
    };
    let sv = CfdSolver::new(
        grid.clone(),
        bc,
        Fluid::default(),
        Turbulence::from_name("standard_ke").unwrap(),
        settings,
    )
    .unwrap();
    (sv, grid)
}

/// nu_t = C_mu k^2 / eps however large: k = 40 m^2/s^2, eps = 1 m^2/s^3 (the approach flow at
/// 5 m in Table 2) gives 144 m^2/s, 1e7 times the air's nu.
#[test]
fn eddy_viscosity_is_not_capped() {
    let (k0, e0) = (40.0, 1.0);
    let (mut sv, _) = channel(20, 20.0, k0, e0, Convection::VanLeer);
    let s = sv.initial_state();
    let want = 0.09 * k0 * k0 / e0;
    let nu = Fluid::default().nu;
    println!(
        "nu_t {:.3} m^2/s (C_mu k^2/eps = {want:.3}; {:.2e} nu)",
        s.nu_t[0],
        s.nu_t[0] / nu
    );
    assert!(want > 1e6 * nu);
    for v in &s.nu_t {
        assert!((v / want - 1.0).abs() < 1e-12, "nu_t {v} vs {want}");
    }
}

/// Decay of free-stream turbulence, k(t) = k0 (1 + (C2-1) eps0 t/k0)^(-1/(C2-1)), t = x/U: the
/// error falls with the cell size at order ~1.5 with van Leer (the limiter clips near the inlet;
/// first order with upwind) and is over ten times smaller than upwind's.
#[test]
fn turbulence_convection_is_second_order() {
    let (u0, k0, e0, c2) = (10.0, 1.0, 5.0, 1.92);
    let err = |nx: usize, conv: Convection| {
        let (mut sv, grid) = channel(nx, u0, k0, e0, conv);
        let mut s = sv.initial_state();
        let rep = sv.solve_steady(&mut s).unwrap();
        assert!(rep.converged, "{nx} {conv:?}");
        // Largest error over the cells up to x = 3.5 m: the outlet cell's face is upwind by the
        // zero-gradient condition (as OpenFOAM's), a local first-order error there only.
        (0..nx)
            .filter(|&i| grid.xc(i) < 3.5)
            .map(|i| {
                let t = grid.xc(i) / u0;
                let ka = k0 * (1.0 + (c2 - 1.0) * e0 * t / k0).powf(-1.0 / (c2 - 1.0));
                (s.k[grid.idx(i, 1)] - ka).abs() / ka
            })
            .fold(0.0, f64::max)
    };
    let (u20, u40) = (err(20, Convection::Upwind), err(40, Convection::Upwind));
    let (v20, v40) = (err(20, Convection::VanLeer), err(40, Convection::VanLeer));
    let (ou, ov) = ((u20 / u40).log2(), (v20 / v40).log2());
    println!("max k error up to x = 3.5 m: upwind {u20:.2e} / {u40:.2e} (order {ou:.2}); van Leer {v20:.2e} / {v40:.2e} (order {ov:.2})");
    assert!(ou > 0.7 && ou < 1.2, "upwind order {ou}");
    assert!(ov > 1.3, "van Leer order {ov}");
    assert!(v40 < 0.1 * u40, "van Leer {v40} vs upwind {u40}");
}
