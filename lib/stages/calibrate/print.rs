//! What the stage tells the user about the scene's times (Eqs. 25-30) and about Table 3's own
//! consistency, before it fits the sweep.

use super::runs::RunSummary;
use crate::calibration::scenario::Snowfall;
use crate::calibration::scene_figures::SceneFigures;
use crate::calibration::table3::{load_cases, table3_bookkeeping, BookkeepingAssumptions};
use crate::cli::StageError;

/// "100 mm in 24.0 h" of a storm given by depth and duration, or its rate.
pub(super) fn storm_text(s: &Snowfall) -> String {
    match *s {
        Snowfall::Duration {
            depth_m,
            duration_s,
        } => format!("{:.0} mm in {:.1} h", depth_m * 1000.0, duration_s / 3600.0),
        Snowfall::WaterEquivalentRate {
            mm_per_h,
            snow_density_kg_m3,
        } => format!("{mm_per_h} mm/h water equivalent at {snow_density_kg_m3} kg/m^3"),
    }
}

/// Per run: how many hours of the storm its simulated seconds stand for (Eq. 27), with the
/// uncertainty of the count at the end (its spread over the last window of the run) and of
/// n_tN (the spread of the beds' n0/h0, `per_m_rel_sd`), added in quadrature.
pub(super) fn print_storm_times(
    storm: &Snowfall,
    per_m: f64,
    per_m_rel_sd: f64,
    runs: &[RunSummary],
) -> Result<(), StageError> {
    let n_tn = storm
        .natural_rate_per_s(per_m)
        .map_err(|e| StageError::bad_input(e.to_string()))?;
    println!("Simulated time against the storm ({}):", storm_text(storm));
    for r in runs {
        let t_n_h = r.n_c / n_tn / 3600.0;
        let rel = ((r.n_c_sd / r.n_c).powi(2) + per_m_rel_sd.powi(2)).sqrt();
        println!(
            "  {}: {:.3} simulated s stand for {t_n_h:.2} h +- {:.2} h of the storm (T_N = n_C / n_tN, Eq. 27; n_C {:.0} +- {:.0} over the window, n_tN {:.4} /s +- {:.1} %)",
            r.name,
            r.t_run_s,
            t_n_h * rel,
            r.n_c,
            r.n_c_sd,
            n_tn,
            100.0 * per_m_rel_sd
        );
    }
    Ok(())
}

pub(super) fn print_scene_figures(
    name: &str,
    f: &SceneFigures,
    mode: u8,
    end_time_s: f64,
    storm: &Snowfall,
) {
    println!(
        "Eqs. (25)-(30) for scene '{name}' under the storm of {}:",
        storm_text(storm)
    );
    println!(
        "  V_s = L W h0 = {:.4} x {:.4} x {:.4} = {:.4e} m^3; V_p = {:.4e} m^3",
        f.roof_length_m, f.span_m, f.h0_m, f.v_s_m3, f.v_p_m3
    );
    println!(
        "  Eq. (25): n_C = V_s/V_p = {:.0} (gaps ignored); with phi = {:.4} ({}): n_C = {:.0}",
        f.n_c_eq25_no_gaps, f.solid_fraction, f.solid_fraction_source, f.n_c
    );
    println!(
        "  Eq. (27): n_tN = {:.4} /s ({:.1} particles per mm of depth), T_N = n_C/n_tN = {:.2} h",
        f.n_tn_per_s,
        f.particles_per_m_depth / 1000.0,
        f.t_n_h
    );
    match (f.t_c_s, f.lambda_n, f.inequality_30) {
        (Some(tc), Some(l), Some(i)) => {
            println!(
                "  Eq. (28): T_C = n_C/n_tC = {tc:.3} s (n_tC = {} /s); Eq. (29): lambda_n = {l:.4e}",
                f.n_tc_per_s
            );
            println!(
                "  Ineq. (30) with T_C = end time {end_time_s} s: lambda_n T_N = {:.3} s, margin {:+.3} s ({:+.1} %), {}",
                i.lambda_n_t_n_s,
                i.margin_s,
                100.0 * i.margin_fraction,
                if i.holds { "holds" } else { "VIOLATED" }
            );
        }
        _ => println!(
            "  Eqs. (28)-(30): input mode {mode} has no inflow (n_tC = 0): T_C is the stable time, \
             lambda_n and inequality (30) are undefined"
        ),
    }
}

pub(super) fn print_table3() -> Result<(), StageError> {
    let f = load_cases()
        .and_then(|rows| table3_bookkeeping(&rows, &BookkeepingAssumptions::default()))
        .map_err(StageError::bad_input)?;
    println!(
        "Table 3 bookkeeping (L = {} m, W = {} m assumed; V_p = {:.4e} m^3):",
        f.assumptions.roof_length_m, f.assumptions.span_m, f.v_p_m3
    );
    for x in &f.findings {
        println!(
            "  [{}] {}{}",
            if x.consistent {
                "consistent"
            } else {
                "INCONSISTENT"
            },
            x.case.map(|c| format!("case {c}: ")).unwrap_or_default(),
            x.text
        );
    }
    Ok(())
}
