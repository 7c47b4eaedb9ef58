//! Eqs. (25)-(33): identities, inequality (30) and its margin, kinetic energies, the snowfall
//! scenario.

use snowdrift::calibration::output::{calibrate_runs, RunInput};
use snowdrift::calibration::{
    gamma_v, inequality_30, kinetic_energy_total, lambda_n, mean_kinetic_energy, n_c_from_volume,
    particle_volume_mean, t_c, t_n, Snowfall,
};
use std::f64::consts::PI;

#[test]
fn calibration_particle_counts_eq25() {
    // d ~ N(3 mm, 0.05 mm): E[d^3] = 27 + 3*3*0.0025 = 27.0225 mm^3.
    let vp = particle_volume_mean(3e-3, 0.05e-3);
    assert!((vp - PI / 6.0 * 27.0225e-9).abs() < 1e-20);
    // Case 1 bed 2.7 m x 11 mm x 0.1 m: Eq. (25) without gaps, and with phi = 0.6046.
    let vs = 2.7 * 0.011 * 0.1;
    let n_no_gaps = n_c_from_volume(vs, vp, 1.0);
    println!(
        "Eq. 25 no gaps {n_no_gaps:.0}, with phi 0.6046: {:.0}",
        n_c_from_volume(vs, vp, 0.6046)
    );
    assert!((n_no_gaps - 209_910.0).abs() < 5.0);
    assert!((n_c_from_volume(vs, vp, 0.6046) - 126_920.0).abs() < 40.0);
}

#[test]
fn calibration_time_identities_and_inequality() {
    let (n_n, n_tn, n_tc) = (124_720.0, 1.46898, 5000.0);
    let tn = t_n(n_n, n_tn).unwrap();
    let tc = t_c(n_n, n_tc).unwrap();
    let lam = lambda_n(n_tn, n_tc);
    // With n_C = n_N (Eq. 26) and T_C from Eq. (28), (30) holds with equality.
    let eq = inequality_30(tc, lam, tn);
    assert!(eq.margin_s.abs() < 1e-9 * tc, "margin {}", eq.margin_s);
    assert!((lam * tn - n_n / n_tc).abs() < 1e-9);
    // A run 20 % longer has margin 0.2 T_C; a shorter one fails.
    let longer = inequality_30(1.2 * tc, lam, tn);
    assert!(longer.holds && (longer.margin_fraction - 0.2).abs() < 1e-12);
    let shorter = inequality_30(0.9 * tc, lam, tn);
    assert!(!shorter.holds && (shorter.margin_s + 0.1 * tc).abs() < 1e-9);
    assert!(t_c(1.0, 0.0).unwrap_err().to_string().contains("mode 1"));
    assert!(t_n(1.0, -1.0).is_err());
    assert!((gamma_v(24.0, 12.0) - 2.0).abs() < 1e-15);
}

#[test]
fn calibration_kinetic_energy_eq31_32() {
    // Particle of 3 mm at 30 kg/m^3: m = 30 * pi/6 * 27e-9 = 4.2412e-7 kg.
    let m = 30.0 * PI / 6.0 * 27e-9;
    let masses = vec![m; 4];
    let speeds = vec![0.0, 1.0, 2.0, 3.0];
    let e = kinetic_energy_total(&masses, &speeds).unwrap();
    assert!((e - 0.5 * m * 14.0).abs() < 1e-20);
    assert!((mean_kinetic_energy(&masses, &speeds).unwrap() - 0.5 * m * 3.5).abs() < 1e-20);
    assert!(kinetic_energy_total(&masses, &speeds[..3]).is_err());
    let e = kinetic_energy_total(&[m], &[f64::NAN]).unwrap_err();
    assert!(e.to_string().contains("particle 0"), "{e}");
}

#[test]
fn calibration_snowfall_scenario_and_runs() {
    let s = Snowfall::cma_snowstorm_case1();
    // 100 mm / 24 h = 4.1667 mm/h.
    let rate = s.depth_rate_m_per_s().unwrap();
    assert!((rate * 1000.0 * 3600.0 - 100.0 / 24.0).abs() < 1e-12);
    // 1269.2 particles per mm (Table 3 case 1) -> n_tN = 126920 / 86400 = 1.46898 /s.
    let per_m = 126_920.0 / 0.1;
    let ntn = s.natural_rate_per_s(per_m).unwrap();
    assert!((ntn - 1.468_981).abs() < 1e-6);
    // Case 3: n_C 68,543 -> T_N 12.96 h (printed 13 h).
    let tn_h = s.physical_time_s(68_543.0, per_m).unwrap() / 3600.0;
    assert!((tn_h - 12.961).abs() < 1e-3);
    // 10 mm/h water equivalent as 100 kg/m^3 snow = 100 mm/h depth.
    let we = Snowfall::WaterEquivalentRate {
        mm_per_h: 10.0,
        snow_density_kg_m3: 100.0,
    };
    assert!((we.depth_rate_m_per_s().unwrap() * 3.6e6 - 100.0).abs() < 1e-9);
    assert!(Snowfall::from_name("bogus")
        .unwrap_err()
        .contains("cma-snowstorm-24h"));

    let runs = vec![
        RunInput {
            name: "case3".into(),
            n_c: 68_543.0,
            n_tc_per_s: 5000.0,
            t_run_s: 19.8,
            mean_ke_j: 1e-7,
            inlet_speed_m_s: 24.0,
            input_mode: 3,
        },
        RunInput {
            name: "case1".into(),
            n_c: 124_720.0,
            n_tc_per_s: 0.0,
            t_run_s: 1.0,
            mean_ke_j: 1e-7,
            inlet_speed_m_s: 24.0,
            input_mode: 1,
        },
    ];
    let (summary, cal) = calibrate_runs(&s, per_m, &runs).unwrap();
    assert!((summary.n_tn_per_s - ntn).abs() < 1e-12);
    let c3 = &cal[0];
    let ineq = c3.inequality_30.unwrap();
    println!(
        "case 3: T_N {:.3} h, lambda_n {:.4e}, lambda_n T_N {:.3} s, margin {:.3} s, acceleration {:.0}",
        c3.t_n_h, c3.lambda_n.unwrap(), ineq.lambda_n_t_n_s, ineq.margin_s, c3.acceleration
    );
    // lambda_n T_N = n_C / n_tC = 13.709 s; margin 19.8 - 13.709 = 6.091 s.
    assert!((ineq.lambda_n_t_n_s - 13.7086).abs() < 1e-3);
    assert!((ineq.margin_s - 6.0914).abs() < 1e-3);
    assert!(cal[1].inequality_30.is_none() && cal[1].t_c_eq28_s.is_none());
    assert!((cal[1].t_n_h - 23.584).abs() < 1e-3);
}
