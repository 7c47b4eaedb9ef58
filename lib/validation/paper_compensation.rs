//! The wind compensation of the paper's cases judged (issue 26, items 4 and 5): principle (3)
//! of Sect. 3.5, "the average particle kinetic energy in each model of different particle
//! transportation mode has to be basically the same", through the Eq. (34) fit of a sweep on
//! the same roof (`snowdrift-calibrate`, its calibration.toml), against the speeds the paper
//! chose.
//!
//! The paper compensates two cases (Sect. 4.5):
//! - Case 4 (inflow only, 500 /s) keeps the energy of Case 3 (inflow only, 5,000 /s, 24 m/s) at
//!   12 m/s. With the fit v = a E^b n^c, keeping another point's energy E_3 at another rate
//!   gives v_4 = v_3 (n_4 / n_3)^c exactly (a and b cancel), so the verdict is on the rate
//!   exponent c alone: the paper's speeds imply c = ln(v_4 / v_3) / ln(n_4 / n_3).
//! - Case 2 (a 0.05 m bed plus 10,000 /s) is run at 15 m/s against Case 1's 24 m/s. Case 1 has
//!   no inflow, so no inflow fit can place it: the energy kept is the calibration's own target
//!   (`--target-run` or `--target-energy` at Case 2's rate), read from the file with its band.
//!
//! The band is two standard errors of the fitted ln v (`PowerLawFit::speed_band`): the fit's
//! uncertainty. A paper speed inside it agrees. Rates are rescaled from Table 3's 0.011 m slab
//! to the sweep's own span (calibration.toml `span_m`). `snowdrift-validate paper` appends the
//! section to the report (`paper::ReportInputs::appendix`).

use super::paper::{CaseResult, TABLE3_SPAN_M};
use crate::calibration::output::{CalibrationReport, CompensatedSpeed};
use crate::calibration::PowerLawFit;
use std::path::{Path, PathBuf};

/// One input mode's Eq. (34) fit from a calibration.toml.
#[derive(Clone, Debug)]
pub struct CompensationFit {
    pub path: PathBuf,
    pub input_mode: u8,
    pub fit: PowerLawFit,
    /// The sweep's slab [m]: its rates are per this span.
    pub span_m: f64,
    /// The file's compensated speed, when it was asked for one in this mode.
    pub target: Option<CompensatedSpeed>,
}

/// The fits of the calibration.toml at `path`: one per input mode that has one (the pooled fit
/// when every point has the same mode).
pub fn load(path: &Path) -> Result<Vec<CompensationFit>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let r: CalibrationReport =
        toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    let span_m = r.span_m.ok_or_else(|| {
        format!(
            "{}: no span_m (the sweep's slab, written by snowdrift-calibrate since 2026-12-24): \
             run snowdrift-calibrate again to rewrite it",
            path.display()
        )
    })?;
    let mut modes: Vec<u8> = r.sweep.iter().map(|p| p.input_mode).collect();
    modes.sort_unstable();
    modes.dedup();
    let mut fits: Vec<(u8, PowerLawFit)> = r
        .fits_by_mode
        .iter()
        .filter_map(|m| m.fit.clone().map(|f| (m.input_mode, f)))
        .collect();
    if let (true, [m], Some(f)) = (fits.is_empty(), modes.as_slice(), r.fit.as_ref()) {
        fits.push((*m, f.clone()));
    }
    if fits.is_empty() {
        return Err(format!(
            "{}: no Eq. (34) fit of a single input mode (modes in the sweep: {modes:?})",
            path.display()
        ));
    }
    let target_mode = |t: &CompensatedSpeed| -> Option<u8> {
        t.fit
            .strip_prefix("input mode ")
            .and_then(|m| m.parse().ok())
            .or_else(|| (modes.len() == 1).then(|| modes[0]))
    };
    Ok(fits
        .into_iter()
        .map(|(m, fit)| CompensationFit {
            path: path.to_path_buf(),
            input_mode: m,
            fit,
            span_m,
            target: r.target.clone().filter(|t| target_mode(t) == Some(m)),
        })
        .collect())
}

/// One case's compensated speed and its verdict.
#[derive(Clone, Debug)]
pub struct Compensation {
    pub label: String,
    pub input_mode: u8,
    /// The case's rate in the sweep's units [1/s per the sweep's span].
    pub rate_per_s: f64,
    /// Whose energy is kept, in words.
    pub kept: String,
    pub speed_m_s: f64,
    pub low_m_s: f64,
    pub high_m_s: f64,
    /// The case's own (the paper's) inlet speed.
    pub paper_m_s: f64,
    pub agrees: bool,
    /// The verdict line.
    pub verdict: String,
}

fn fit_for(fits: &[CompensationFit], mode: u8) -> Option<&CompensationFit> {
    fits.iter().find(|f| f.input_mode == mode)
}

fn rate_in(f: &CompensationFit, c: &CaseResult) -> f64 {
    c.inflow_per_s * f.span_m / TABLE3_SPAN_M
}

/// What the two case runs themselves measured: `c`'s mean particle energy against
/// `reference`'s, the ratio to `digits` decimals (empty when either is missing).
fn runs_sentence(c: &CaseResult, reference: Option<&CaseResult>, digits: usize) -> String {
    match reference {
        Some(r) if c.mean_ke_j > 0.0 && r.mean_ke_j > 0.0 => format!(
            " The runs themselves: {} at {:.0} m/s ended with a mean particle energy {:.3e} J, \
             {:.digits$} times {}'s {:.3e} J at {:.0} m/s.",
            c.label,
            c.inlet_speed_m_s,
            c.mean_ke_j,
            c.mean_ke_j / r.mean_ke_j,
            r.label,
            r.mean_ke_j,
            r.inlet_speed_m_s
        ),
        _ => String::new(),
    }
}

/// Case 4 keeps Case 3's energy: v_4 = v_3 (n_4 / n_3)^c.
fn keep_other_case(c: &CaseResult, reference: &CaseResult, f: &CompensationFit) -> Compensation {
    let (n, n_ref) = (rate_in(f, c), rate_in(f, reference));
    let ln_ratio = (n / n_ref).ln();
    let v = reference.inlet_speed_m_s * (n / n_ref).powf(f.fit.c);
    let x = [0.0, 0.0, ln_ratio];
    let (lo, hi) = f.fit.speed_band(v, x, 2.0);
    let agrees = (lo..=hi).contains(&c.inlet_speed_m_s);
    let implied_c = (c.inlet_speed_m_s / reference.inlet_speed_m_s).ln() / ln_ratio;
    let se_c = f.fit.ln_speed_se([0.0, 0.0, 1.0]);
    let why = if agrees {
        "the sweep supports the paper's choice".to_string()
    } else if f.fit.c.abs() <= 2.0 * se_c {
        format!(
            "on this roof the mean energy of a run in this mode hardly depends on the rate, so \
             principle (3) asks for no slower wind at {:.2} times the rate",
            n / n_ref
        )
    } else {
        "the fit's rate dependence does not carry the paper's change of speed".to_string()
    };
    let runs = runs_sentence(c, Some(reference), 3);
    let verdict = format!(
        "- {}: keeping {}'s mean particle energy at {:.1} /s instead of {:.1} /s (per {:.3} m), the \
         input-mode-{} fit gives v_b {v:.1} m/s (2 standard errors: {lo:.1} - {hi:.1}) against \
         the paper's {:.0} m/s: {}. The paper's two speeds imply a rate exponent c = {implied_c:.3}; \
         the fit's is {:.4} +/- {se_c:.4} ({:.0} standard errors apart): {why}.{runs}",
        c.label,
        reference.label,
        n,
        n_ref,
        f.span_m,
        f.input_mode,
        c.inlet_speed_m_s,
        if agrees { "agrees" } else { "does not agree" },
        f.fit.c,
        if se_c > 0.0 {
            (implied_c - f.fit.c).abs() / se_c
        } else {
            f64::INFINITY
        },
    );
    Compensation {
        label: c.label.clone(),
        input_mode: f.input_mode,
        rate_per_s: n,
        kept: format!(
            "{}'s (fit at {:.0} m/s, {n_ref:.1} /s)",
            reference.label, reference.inlet_speed_m_s
        ),
        speed_m_s: v,
        low_m_s: lo,
        high_m_s: hi,
        paper_m_s: c.inlet_speed_m_s,
        agrees,
        verdict,
    }
}

/// Case 2 keeps the calibration's own target energy at its rate.
fn keep_target(
    c: &CaseResult,
    case1: Option<&CaseResult>,
    f: &CompensationFit,
) -> Result<Compensation, String> {
    let n = rate_in(f, c);
    let t = f
        .target
        .as_ref()
        .filter(|t| (t.target_rate_per_s / n - 1.0).abs() < 0.01)
        .ok_or_else(|| {
            format!(
                "- {}: not judged: {} has no compensated speed at this case's rate {n:.1} /s (per \
                 {:.3} m) in input mode {}; run snowdrift-calibrate with --target-rate {n:.1}",
                c.label,
                f.path.display(),
                f.span_m,
                f.input_mode
            )
        })?;
    let (v, lo, hi) = (
        t.inlet_speed_m_s,
        t.inlet_speed_low_m_s,
        t.inlet_speed_high_m_s,
    );
    if !(lo <= v && v <= hi) {
        return Err(format!(
            "- {}: not judged: {}'s target has no band (written before the band was kept); run \
             snowdrift-calibrate again",
            c.label,
            f.path.display()
        ));
    }
    let agrees = (lo..=hi).contains(&c.inlet_speed_m_s);
    let runs = runs_sentence(c, case1, 2);
    let verdict = format!(
        "- {}: keeping the calibration's target energy {:.3e} J (its bed-plus-inflow stand-in for \
         Case 1, which has no inflow for the fit to place) at {n:.1} /s (per {:.3} m), the \
         input-mode-{} fit gives v_b {v:.1} m/s (2 standard errors: {lo:.1} - {hi:.1}) against \
         the paper's {:.0} m/s ({:.2} times): {}.{runs}",
        c.label,
        t.target_mean_ke_j,
        f.span_m,
        f.input_mode,
        c.inlet_speed_m_s,
        v / c.inlet_speed_m_s,
        if agrees { "agrees" } else { "does not agree" },
    );
    Ok(Compensation {
        label: c.label.clone(),
        input_mode: f.input_mode,
        rate_per_s: n,
        kept: format!("the calibration's target, {:.3e} J", t.target_mean_ke_j),
        speed_m_s: v,
        low_m_s: lo,
        high_m_s: hi,
        paper_m_s: c.inlet_speed_m_s,
        agrees,
        verdict,
    })
}

/// The report's section: a table of the compensated speeds and a verdict per compensated case
/// (Case 2, Case 4), or why a case is not judged. Empty when no fit was given.
pub fn section(cases: &[CaseResult], fits: &[CompensationFit]) -> String {
    if fits.is_empty() {
        return String::new();
    }
    let of_case = |k: u8| cases.iter().find(|c| c.table == 3 && c.case == k);
    let (mut done, mut notes) = (vec![], vec![]);
    for (k, reference) in [(2u8, 1u8), (4, 3)] {
        let Some(c) = of_case(k) else { continue };
        let Some(f) = fit_for(fits, c.input_mode) else {
            notes.push(format!(
                "- {}: not judged: no Eq. (34) fit of input mode {} among the calibration files",
                c.label, c.input_mode
            ));
            continue;
        };
        let r = of_case(reference);
        let judged = match r {
            Some(r) if r.input_mode == c.input_mode && r.inflow_per_s > 0.0 => {
                Ok(keep_other_case(c, r, f))
            }
            _ => keep_target(c, r, f),
        };
        match judged {
            Ok(j) => done.push(j),
            Err(e) => notes.push(e),
        }
    }
    let mut md = String::from(
        "\n## Wind compensation (principle 3, Eq. 34)\n\nThe compensated inlet speed of each case \
         the paper compensates, from the Eq. (34) fit of the sweep on this roof, beside the \
         speed the paper ran it at (lib/validation/paper_compensation.rs says how each is \
         made). Fits:\n\n",
    );
    for f in fits {
        md.push_str(&format!(
            "- input mode {}: v = {:.1} E^{:.4} n^{:.4} (standard errors of b and c {:.4}, {:.4}; \
             R^2 of ln v {:.3}; {} points; rates per {:.3} m) from {}\n",
            f.input_mode,
            f.fit.a,
            f.fit.b,
            f.fit.c,
            f.fit.se_b,
            f.fit.se_c,
            f.fit.r2_log,
            f.fit.n_points,
            f.span_m,
            f.path.display()
        ));
    }
    if !done.is_empty() {
        md.push_str(
            "\n| case | input mode | rate (/s, the sweep's span) | energy kept | compensated v_b (m/s) | 2 standard errors (m/s) | paper v_b (m/s) |\n|---|---|---|---|---|---|---|\n",
        );
        for j in &done {
            md.push_str(&format!(
                "| {} | {} | {:.1} | {} | {:.1} | {:.1} - {:.1} | {:.0} |\n",
                j.label,
                j.input_mode,
                j.rate_per_s,
                j.kept,
                j.speed_m_s,
                j.low_m_s,
                j.high_m_s,
                j.paper_m_s
            ));
        }
    }
    md.push('\n');
    for line in done.iter().map(|j| j.verdict.clone()).chain(notes) {
        md.push_str(&line);
        md.push('\n');
    }
    md
}
