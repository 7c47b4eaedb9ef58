//! k-omega SST (Menter 1994, 2003): the constants against the log layer they were chosen for,
//! the blending functions at their limits, the eddy-viscosity limiter, and decaying homogeneous
//! turbulence in the solver against its analytical solution. The backward-facing step is in
//! `cfd_bfs.rs`.

use snowdrift::cfd::turbulence::KOmegaSst;
use snowdrift::cfd::{BoundaryConditions, CfdSolver, Fluid, Settings, SideBc, Turbulence};
use snowdrift::mesh::Grid;

/// Each set satisfies the log-layer relation alpha = beta/beta* - sigma_w kappa^2 / sqrt(beta*)
/// with kappa = 0.41 (Menter 1994, Eq. 9 and below; Wilcox 2006, Sect. 4.6.1).
#[test]
fn constants_reproduce_the_log_layer() {
    let m = KOmegaSst::default();
    let kappa: f64 = 0.41;
    for set in [m.inner, m.outer] {
        let alpha = set.beta / m.beta_star - set.sigma_w * kappa * kappa / m.beta_star.sqrt();
        println!(
            "alpha {:.4} from the log law, {:.4} in the set",
            alpha, set.alpha
        );
        assert!(
            (alpha - set.alpha).abs() < 5e-3,
            "{alpha} against {}",
            set.alpha
        );
    }
}

#[test]
fn blending_functions_at_their_limits() {
    let m = KOmegaSst::default();
    let nu = 1.5e-5;
    // A boundary layer 0.1 m thick: k 1 m^2/s^2, omega 100 1/s.
    let (k, w) = (1.0, 100.0);
    // Near the wall: the k-omega set (F1 -> 1) and the limiter active (F2 -> 1).
    assert!(m.f1(k, w, 1e-3, nu, 1e-10) > 0.999);
    assert!(m.f2(k, w, 1e-3, nu) > 0.999);
    // Far from it: the k-epsilon set (F1, F2 -> 0).
    assert!(m.f1(k, w, 10.0, nu, 1e-10) < 1e-6);
    assert!(m.f2(k, w, 10.0, nu) < 1e-3);
    // No wall at all (infinite distance): exactly the k-epsilon set.
    assert_eq!(m.f1(k, w, f64::INFINITY, nu, 1e-10), 0.0);
    let mid = m.blend(0.5);
    assert!((mid.beta - 0.5 * (0.075 + 0.0828)).abs() < 1e-15);
    assert!((mid.sigma_k - 0.925).abs() < 1e-15);
}

/// nu_t = k/omega until the strain exceeds a1 omega / F2; then the Bradshaw limit: the shear
/// stress nu_t S is a1 k.
#[test]
fn eddy_viscosity_limiter() {
    let m = KOmegaSst::default();
    let (k, w) = (2.0, 50.0);
    assert!((m.nu_t(k, w, 1.0, 1.0) - k / w).abs() < 1e-15);
    let strain = 1000.0;
    assert!((m.nu_t(k, w, strain, 1.0) * strain - 0.31 * k).abs() < 1e-12);
    // Far from walls (F2 = 0) no limit.
    assert!((m.nu_t(k, w, strain, 0.0) - k / w).abs() < 1e-15);
    assert!((m.limited_production(5.0, 1.0, 1.0) - 0.9).abs() < 1e-15);
    assert_eq!(m.limited_production(0.5, 1.0, 1.0), 0.5);
}

/// Decaying homogeneous turbulence in a closed slip box with the air at rest, no wall: F1 = 0,
/// so the k-epsilon set governs: domega/dt = -beta2 omega^2, dk/dt = -beta* k omega, whose
/// solution is omega = omega0 / (1 + beta2 omega0 t), k = k0 (1 + beta2 omega0 t)^(-beta*/beta2)
/// (Wilcox 2006, Sect. 4.6.1: the decay exponent beta*/beta, 1.087 here, 1.2 with the inner set,
/// which would be 4 % lower at the end).
#[test]
fn decaying_turbulence_follows_the_analytical_decay() {
    let grid = Grid::uniform(6, 6, 1.0, 1.0, 1.0);
    let bc = BoundaryConditions {
        west: SideBc::Symmetry,
        east: SideBc::Symmetry,
        south: SideBc::Symmetry,
        north: SideBc::Symmetry,
    };
    let mut sv = CfdSolver::new(
        grid,
        bc,
        Fluid {
            rho: 1.2,
            nu: 1.5e-5,
        },
        Turbulence::from_name("k_omega_sst").unwrap(),
        Settings::default(),
    )
    .unwrap();
    let m = KOmegaSst::default();
    let (k0, w0) = (1.0, 10.0);
    let mut s = sv.initial_state();
    s.k.iter_mut().for_each(|v| *v = k0);
    s.eps.iter_mut().for_each(|v| *v = m.epsilon(k0, w0));
    sv.update_nu_t(&mut s);
    let dt = 1e-3;
    for _ in 0..2000 {
        sv.step(&mut s, dt).unwrap();
    }
    let t = 2.0;
    let x = 1.0 + m.outer.beta * w0 * t;
    let (k_want, w_want) = (k0 * x.powf(-m.beta_star / m.outer.beta), w0 / x);
    let (k, w) = (s.k[14], m.omega(s.k[14], s.eps[14]));
    println!("t = 2 s: k {k:.5} (analytical {k_want:.5}), omega {w:.5} ({w_want:.5})");
    assert!((k / k_want - 1.0).abs() < 5e-3, "k {k} against {k_want}");
    assert!(
        (w / w_want - 1.0).abs() < 5e-3,
        "omega {w} against {w_want}"
    );
    // Homogeneous: every cell alike, to the transient line solver's tolerance (1e-6 of the
    // step's initial residual, compounded over the steps).
    let spread = s.k.iter().fold(0.0f64, |a, &v| a.max((v - k).abs())) / k;
    println!("largest difference between cells {spread:.2e}");
    assert!(spread < 1e-4);
}

/// The no-snow air over the Case 1 roof (its 205 x 90 mesh) with SST, through the air stage:
/// against OpenFOAM v1912's kOmegaSST on the same mesh (committed in benches/peers/openfoam/
/// results, the same wall functions) every u/U0 profile within the stage's 0.10 U0, and the
/// near-roof recirculation over x/H 1-2.5 within 0.05 of OpenFOAM's -0.469 and within 0.1 of
/// the wind tunnel's -0.4 (Tsuchiya et al. 2002, the paper's Fig. 8), which the k-epsilon
/// models miss (-0.01 to +0.02, docs/verification.md).
#[test]
fn case1_roof_recirculation_matches_openfoam_sst() {
    use snowdrift::scene::Scene;
    use snowdrift::stages::air::compare_models;
    use std::path::Path;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let ls = Scene::load(root.join("pipelines/tsuchiya2002.toml")).unwrap();
    let grid = snowdrift::mesh::build_stepped_roof(&ls.scene);
    let dir = root.join("target/test-out/cfd_sst_case1");
    let rows = compare_models(
        &ls,
        &grid,
        &["k_omega_sst".to_string()],
        &root.join("benches/peers/openfoam/results"),
        &dir,
        true,
        false,
    )
    .unwrap();
    let row = &rows[0];
    let peer = row.peer.as_ref().expect("OpenFOAM kOmegaSST for this mesh");
    let (_, profiles, pass) = row.agreement().unwrap();
    println!(
        "SST: min u/U0 over x/H 1-2.5 {:.3} (OpenFOAM {:.3}, wind tunnel -0.4), mean {:.3} ({:.3}), {} iterations; largest profile differences {:?}",
        row.figures.min_u_mid, peer.min_u_mid, row.figures.mean_u_mid, peer.mean_u_mid, row.iterations, profiles
    );
    assert!(pass, "profiles {profiles:?}");
    assert!((row.figures.min_u_mid - peer.min_u_mid).abs() < 0.05);
    assert!((row.figures.min_u_mid + 0.4).abs() < 0.1);
}

/// The wall-cell omega is the log-law epsilon over C_mu k (the two wall treatments agree), and
/// the cross-diffusion measure is 2 sigma_w2 / omega grad k . grad omega, floored at 1e-10.
#[test]
fn wall_omega_and_cross_diffusion() {
    use snowdrift::cfd::turbulence::wall::{wall_epsilon, wall_omega};
    let (k, y) = (0.7, 0.004);
    assert!((0.09 * k * wall_omega(k, y) / wall_epsilon(k, y) - 1.0).abs() < 1e-12);
    let m = KOmegaSst::default();
    assert!((m.cd_kw(3.0, 2.0) - 2.0 * 0.856 * 3.0 / 2.0).abs() < 1e-12);
    assert_eq!(m.cd_kw(-3.0, 2.0), 1e-10);
}
