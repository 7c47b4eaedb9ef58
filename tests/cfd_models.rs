//! Turbulence closures and wall functions against their defining formulas.

use snowdrift::cfd::turbulence::wall::{shear_coefficient, wall_epsilon, E_WALL, KAPPA};
use snowdrift::cfd::turbulence::{
    KEpsClosure, KatoLaunder, RealizableKe, StandardKe, Turbulence, VelocityGradient,
};

#[test]
fn names_select_models_and_list_valid_ones() {
    // Each name selects a model whose own name selects it again ("none" is laminar's alias).
    for n in Turbulence::NAMES {
        let m = Turbulence::from_name(n).unwrap();
        assert_eq!(Turbulence::from_name(m.name()).unwrap(), m);
    }
    assert_eq!(Turbulence::from_name("none").unwrap().name(), "laminar");
    let e = Turbulence::from_name("kw_sst").unwrap_err();
    assert_eq!((e.kind, e.name.as_str()), ("turbulence model", "kw_sst"));
    let text = e.to_string();
    assert!(
        text.contains("realizable_ke") && text.contains("laminar"),
        "{text}"
    );
}

#[test]
fn log_law_wall_shear() {
    // A point in the log layer: u_tau 1 m/s, y+ = 100; U from the log law, k = u_tau^2/sqrt(C_mu).
    let (nu, utau) = (1.5e-5, 1.0);
    let y = 100.0 * nu / utau;
    let u = utau / KAPPA * (E_WALL * 100.0f64).ln();
    let k = utau * utau / 0.09f64.sqrt();
    let tau = shear_coefficient(nu, y, Some(k)) * u;
    println!("log law: tau_w/rho = {tau:.6} (exact 1)");
    assert!((tau - 1.0).abs() < 1e-9);
    // Viscous sublayer (y* = 5): linear law.
    let y = 5.0 * nu / utau;
    assert!((shear_coefficient(nu, y, Some(k)) - nu / y).abs() < 1e-15);
    // Equilibrium dissipation u_tau^3/(kappa y).
    let y = 0.01;
    assert!((wall_epsilon(k, y) - utau.powi(3) / (KAPPA * y)).abs() < 1e-9);
}

#[test]
fn closures_in_simple_shear_and_pure_strain() {
    let shear = VelocityGradient {
        dudz: 10.0,
        ..Default::default()
    };
    let strain = VelocityGradient {
        dudx: 5.0,
        dwdz: -5.0,
        ..Default::default()
    };
    let (k, eps, nu_t) = (1.0, 3.0, 0.03);
    let std = StandardKe::default();
    let kl = KatoLaunder::default();
    // Simple shear: S = Omega = 10, both give nu_t S^2.
    assert!((std.production(nu_t, &shear) - 3.0).abs() < 1e-12);
    assert!((kl.production(nu_t, &shear) - 3.0).abs() < 1e-12);
    // Pure strain (stagnation): S = sqrt(2 (25 + 25)) = 10, Omega = 0 -> Kato-Launder P = 0.
    assert!((std.production(nu_t, &strain) - 3.0).abs() < 1e-12);
    assert_eq!(kl.production(nu_t, &strain), 0.0);
    // Realizable C_mu in simple shear: S_ij S_ij = W_ij W_ij = 50, W = 0 -> A_s = sqrt(6) cos(pi/6),
    // U* = 10, C_mu = 1/(4.04 + A_s * 10 k/eps).
    let rk = RealizableKe::default();
    let a_s = 6f64.sqrt() * (std::f64::consts::PI / 6.0).cos();
    let want = 1.0 / (4.04 + a_s * 10.0 * k / eps);
    assert!((rk.c_mu(k, eps, &shear) - want).abs() < 1e-12);
    // Equilibrium log layer: S k/eps = 1/sqrt(C_mu) -> the realizable C_mu is close to 0.09.
    let eta = 3.33;
    let cm = rk.c_mu(1.0, 10.0 / eta, &shear);
    println!("realizable C_mu at S k/eps = 3.33: {cm:.4} (standard 0.09)");
    assert!((cm - 0.09).abs() < 0.02);
    // Realizable epsilon source: C1 = max(0.43, eta/(eta+5)), sink C2 eps^2/(k + sqrt(nu eps)).
    let (ex, im) = rk.eps_source(k, eps, 0.0, &shear, 1e-5);
    let eta = 10.0 * k / eps;
    assert!((ex - (eta / (eta + 5.0)).max(0.43) * 10.0 * eps).abs() < 1e-12);
    assert!((im - 1.9 * eps / (k + (1e-5f64 * eps).sqrt())).abs() < 1e-12);
    let (ex, im) = std.eps_source(k, eps, 3.0, &shear, 1e-5);
    assert!((ex - 1.44 * eps / k * 3.0).abs() < 1e-12 && (im - 1.92 * eps / k).abs() < 1e-12);
}
