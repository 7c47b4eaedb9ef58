//! The criteria applied to a finished run: each gives a verdict with the measured figures beside
//! the expected ones, so the report reads as a table.

use super::criteria::{Criteria, FurtherRoof, Judgement};
use crate::profile::reach::drift_from_x_over_h;
use crate::profile::recirculation::{Recirculation, Zone};
use crate::profile::{detect_stable, StableMeasure};
use serde::Serialize;

/// What the run and the profile stage produced, as the judge needs it.
#[derive(Clone, Debug)]
pub struct Evidence {
    /// Final depth profile: bin centres (x/H from the windward edge) and s/S_d.
    pub x_over_h: Vec<f64>,
    pub s_over_sd: Vec<f64>,
    /// Bins at the step end averaged for the pit depth.
    pub end_bins: usize,
    /// s/s_max per snapshot, with the snapshot times.
    pub evolution_times_s: Vec<f64>,
    pub evolution_s_over_smax: Vec<Vec<f64>>,
    /// The run's diagnostics (one entry per CFD step), counted in simulated particles.
    pub balance: Vec<BalanceRow>,
    /// Grains of the expected count's slab one simulated particle stands for: l^3 under coarse
    /// graining (`[dem] coarse_grain_factor` l) times (the count's span / the scene's span);
    /// 1 for Case 1 as the paper ran it. Table 3's n_C counts grains in its slab.
    pub grains_per_particle: f64,
    /// Largest relative momentum imbalance of the exchange over the run.
    pub max_momentum_imbalance: f64,
    /// Reversed flow on the probe line, with and without snow (None: no fluid maps).
    pub flow_with_snow: Option<Recirculation>,
    pub flow_without_snow: Option<Recirculation>,
    /// The final profile of each further snow-covered roof (profile/roof-<k>/).
    pub further_roofs: Vec<RoofProfile>,
}

/// One further roof's final depth profile: x/H from its own windward edge and s/S_d.
#[derive(Clone, Debug, PartialEq)]
pub struct RoofProfile {
    pub roof: usize,
    pub x_over_h: Vec<f64>,
    pub s_over_sd: Vec<f64>,
}

/// Particle counts of one diagnostics row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalanceRow {
    pub time_s: f64,
    pub on_roof: f64,
    pub airborne: f64,
    pub removed: f64,
    pub inserted: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Status {
    Pass,
    Fail,
    /// Measured, not judged (`judgement = "report"`, or nothing to compare with).
    Info,
}

impl Status {
    pub fn label(self) -> &'static str {
        match self {
            Status::Pass => "PASS",
            Status::Fail => "FAIL",
            Status::Info => "info",
        }
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct Verdict {
    pub id: String,
    pub title: String,
    pub status: Status,
    pub measured: String,
    pub expected: String,
}

/// Exact particle bookkeeping and momentum balance of the exchange: always required, on any scene.
/// The balance compares the drag the grains got with what the air took at its new velocity
/// (`coupling::exchange::MomentumExchange::air_force`): the semi-implicit source S_e - B u
/// hands over B (u^{n+1} - u^n) less than the grains took, first order in the CFD step, so the
/// allowed share is the scheme's, not round-off. 5 % per step lies five times above the
/// largest share measured on the quick scene and on the coarse-grained Case 1
/// (validation/README.md) and at half of a fault of the hand-over (a tenth of the sources
/// missing shows as 0.1).
pub const MOMENTUM_IMBALANCE_MAX: f64 = 5e-2;

fn status(ok: bool, j: Judgement) -> Status {
    match (j, ok) {
        (Judgement::Report, _) => Status::Info,
        (Judgement::Required, true) => Status::Pass,
        (Judgement::Required, false) => Status::Fail,
    }
}

/// Least-squares slope of y over x (0 without spread in x).
pub(crate) fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    if sxx > 0.0 {
        sxy / sxx
    } else {
        0.0
    }
}

fn zone_text(z: &Option<Zone>) -> String {
    match z {
        Some(z) => format!(
            "x/H {:.2}-{:.2}, min u/U0 {:.3}",
            z.start_x_over_h, z.end_x_over_h, z.min_u_over_u0
        ),
        None => "none".into(),
    }
}

/// |strongest backflow| of a zone, 0 without one.
fn strength(z: &Option<Zone>) -> f64 {
    z.as_ref().map_or(0.0, |z| (-z.min_u_over_u0).max(0.0))
}

pub fn judge(c: &Criteria, e: &Evidence) -> Vec<Verdict> {
    let mut out = vec![integrity(e)];
    out.push(drift_rise(c, e));
    out.extend(c.further_roofs.iter().map(|f| further_roof(f, e)));
    out.push(end_pit(c, e));
    out.push(stable(c, e));
    out.push(particles(c, e));
    out.push(flow(c, e));
    out
}

fn integrity(e: &Evidence) -> Verdict {
    let initial = e
        .balance
        .first()
        .map(|r| r.on_roof + r.airborne + r.removed - r.inserted);
    let broken = initial.and_then(|n0| {
        e.balance
            .iter()
            .find(|r| r.on_roof + r.airborne + r.removed - r.inserted != n0)
    });
    let ok =
        initial.is_some() && broken.is_none() && e.max_momentum_imbalance <= MOMENTUM_IMBALANCE_MAX;
    let measured = match (initial, broken) {
        (None, _) => "no diagnostics rows".into(),
        (Some(n0), Some(r)) => format!(
            "at t = {:.4} s: {} + {} + {} - {} != {n0}",
            r.time_s, r.on_roof, r.airborne, r.removed, r.inserted
        ),
        (Some(n0), None) => {
            let r = e.balance[e.balance.len() - 1];
            format!(
                "{} rows, each on roof + airborne + removed - inserted = {n0} (last: {} + {} + {} \
                 - {}); max momentum imbalance {:.1e}",
                e.balance.len(),
                r.on_roof,
                r.airborne,
                r.removed,
                r.inserted,
                e.max_momentum_imbalance
            )
        }
    };
    Verdict {
        id: "0".into(),
        title: "bookkeeping: particle count and exchanged momentum balance".into(),
        status: if ok { Status::Pass } else { Status::Fail },
        measured,
        expected: format!(
            "count exact in every row; relative momentum imbalance <= {MOMENTUM_IMBALANCE_MAX:.0e}"
        ),
    }
}

fn drift_rise(c: &Criteria, e: &Evidence) -> Verdict {
    let r = &c.drift_rise;
    let (ok, measured, expected) = rise(
        &e.x_over_h,
        &e.s_over_sd,
        r.to_x_over_h,
        r.peak_window_x_over_h,
        r.reach_window_x_over_h,
    );
    Verdict {
        id: "1".into(),
        title: "s/S_d rises from the windward edge toward the leeward end".into(),
        status: status(ok, r.judgement),
        measured,
        expected,
    }
}

fn further_roof(f: &FurtherRoof, e: &Evidence) -> Verdict {
    let (ok, measured, expected) = match e.further_roofs.iter().find(|p| p.roof == f.roof) {
        Some(p) => rise(
            &p.x_over_h,
            &p.s_over_sd,
            f.to_x_over_h,
            f.peak_window_x_over_h,
            f.reach_window_x_over_h,
        ),
        None => (
            false,
            format!(
                "no profile of roof {} (profile/roof-{}/profile.csv)",
                f.roof, f.roof
            ),
            String::new(),
        ),
    };
    Verdict {
        id: format!("1.{}", f.roof),
        title: format!(
            "roof {}: s/S_d rises from its windward edge toward its leeward end",
            f.roof
        ),
        status: status(ok, f.judgement),
        measured,
        expected,
    }
}

/// Whether s/S_d rises over x/H 0..`to` (least-squares slope > 0), peaks in `window` and, when
/// `reach` is given, begins (`profile::reach`) within it; with the measured and expected text.
fn rise(
    x_over_h: &[f64],
    s_over_sd: &[f64],
    to: f64,
    window: [f64; 2],
    reach: Option<[f64; 2]>,
) -> (bool, String, String) {
    let (x, y): (Vec<f64>, Vec<f64>) = x_over_h
        .iter()
        .zip(s_over_sd)
        .filter(|(x, _)| **x <= to)
        .map(|(a, b)| (*a, *b))
        .unzip();
    let k = slope(&x, &y);
    let (mut ip, mut peak) = (0, f64::NEG_INFINITY);
    for (j, &v) in s_over_sd.iter().enumerate() {
        if v > peak {
            (ip, peak) = (j, v);
        }
    }
    let x_peak = x_over_h.get(ip).copied().unwrap_or(f64::NAN);
    let [a, b] = window;
    let mut ok = x.len() >= 2 && k > 0.0 && x_peak >= a && x_peak <= b;
    let mut measured = format!(
        "slope of s/S_d over x/H 0-{to:.2}: {k:+.3} per H; peak s/S_d {peak:.3} at x/H {x_peak:.2}"
    );
    let mut expected = format!("slope > 0; peak in x/H {a:.2}-{b:.2}");
    if let Some([c, d]) = reach {
        let from = drift_from_x_over_h(x_over_h, s_over_sd);
        // NaN (no bin deeper than S_d: no drift) fails the comparison.
        ok &= from >= c && from <= d;
        measured += &format!("; drift (s/S_d > 1) from x/H {from:.2}");
        expected += &format!("; drift from x/H {c:.2}-{d:.2}");
    }
    (ok, measured, expected)
}

fn end_pit(c: &Criteria, e: &Evidence) -> Verdict {
    let n = e.s_over_sd.len();
    let m = e.end_bins.clamp(1, n.max(1));
    let (ok, measured) = if n > m {
        let end = e.s_over_sd[n - m..].iter().sum::<f64>() / m as f64;
        let upstream = e.s_over_sd[..n - m]
            .iter()
            .cloned()
            .fold(f64::NEG_INFINITY, f64::max);
        let depth = upstream - end;
        (
            depth >= c.end_pit.min_depth_over_sd,
            format!(
                "s/S_d over the last {m} bins {end:.3}, peak upstream {upstream:.3}: pit {depth:.3} S_d"
            ),
        )
    } else {
        (false, format!("only {n} bins"))
    };
    Verdict {
        id: "2".into(),
        title: "an eroded pit at the leeward end of the drift roof".into(),
        status: status(ok, c.end_pit.judgement),
        measured,
        expected: format!(
            "pit >= {:.2} S_d below the peak",
            c.end_pit.min_depth_over_sd
        ),
    }
}

fn stable(c: &Criteria, e: &Evidence) -> Verdict {
    let s = &c.stable_state;
    let t_end = e.evolution_times_s.last().copied().unwrap_or(0.0);
    let (ok, measured) = match detect_stable(
        &e.evolution_times_s,
        &e.evolution_s_over_smax,
        s.rule(),
    ) {
        Err(err) => (false, err.to_string()),
        Ok(st) => {
            let or_na = |v: Option<f64>| v.map_or("n/a".into(), |v| format!("{v:.3}"));
            let when = st.t_stable_s.map_or("not reached".into(), |t| {
                format!("stable from t = {t:.3} s (paper: {:.1} s)", s.paper_time_s)
            });
            let (judged, other) = st.describe(3);
            let why = st
                .why_not(Some(&e.x_over_h), 3)
                .map_or(String::new(), |w| format!(". Why not: {w}"));
            (
                st.stable_at_end,
                format!(
                    "{when}; {judged}; run ended at t = {t_end:.3} s (cap {:.2} s). \
                     Reported, not judged: {other}, snapshot-to-snapshot change (median over the last {w} s) {}{why}",
                    s.cap_time_s,
                    or_na(st.snapshot_noise_floor),
                    w = s.window_s,
                ),
            )
        }
    };
    let how = match s.measure {
        StableMeasure::WindowMean => format!("{} s means", s.window_s),
        StableMeasure::Snapshot => "snapshots".into(),
    };
    Verdict {
        id: "3".into(),
        title: "a stable state is reached".into(),
        status: status(ok, s.judgement),
        measured,
        expected: format!(
            "s/s_max changes < {:.0} % over {} s ({how})",
            100.0 * s.tolerance,
            s.window_s
        ),
    }
}

fn particles(c: &Criteria, e: &Evidence) -> Verdict {
    let p = &c.particles_on_roof;
    let last = e.balance.last().map(|r| r.on_roof);
    let (ok, measured, expected) = match (last, p.expected) {
        (None, _) => (false, "no diagnostics".into(), "-".into()),
        (Some(n), Some(x)) => {
            let g = e.grains_per_particle;
            let grains = n * g;
            let rel = (grains - x as f64) / x as f64;
            let count = if g == 1.0 {
                format!("{n}")
            } else {
                format!("{n} simulated x {g:.4} = {grains:.0} grains of the paper's slab")
            };
            (
                rel.abs() <= p.relative_tolerance,
                format!("{count} on the roof ({:+.1} %)", 100.0 * rel),
                format!(
                    "{x} +- {:.0} % (Table 3, n_C)",
                    100.0 * p.relative_tolerance
                ),
            )
        }
        (Some(n), None) => (
            true,
            format!("{n} on the roof"),
            "no published count for this scene".into(),
        ),
    };
    let st = if p.expected.is_none() {
        Status::Info
    } else {
        status(ok, p.judgement)
    };
    Verdict {
        id: "4".into(),
        title: "particles left on the drift roof".into(),
        status: st,
        measured,
        expected,
    }
}

fn flow(c: &Criteria, e: &Evidence) -> Verdict {
    let (w, wo) = match (&e.flow_with_snow, &e.flow_without_snow) {
        (Some(w), Some(wo)) => (w, wo),
        _ => {
            return Verdict {
                id: "5".into(),
                title: "step vortex no stronger with snow than without".into(),
                status: status(false, c.flow.judgement),
                measured: "no u fields with and without snow to compare".into(),
                expected: "fluid maps from the run and flow0.h5".into(),
            }
        }
    };
    let (sw, so) = (strength(&w.step_vortex), strength(&wo.step_vortex));
    let ok = sw <= so + c.flow.strength_tolerance;
    Verdict {
        id: "5".into(),
        title: "step vortex no stronger with snow than without".into(),
        status: status(ok, c.flow.judgement),
        measured: format!(
            "without snow: bubble {}, step vortex {}{}; with snow: bubble {}, step vortex {}{}",
            zone_text(&wo.leading_edge_bubble),
            zone_text(&wo.step_vortex),
            if wo.merged { " (one zone)" } else { "" },
            zone_text(&w.leading_edge_bubble),
            zone_text(&w.step_vortex),
            if w.merged { " (one zone)" } else { "" },
        ),
        expected: format!(
            "|min u/U0| of the step vortex with snow <= without + {:.2}",
            c.flow.strength_tolerance
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::validation::criteria::Criteria;
    use std::path::Path;

    fn case1() -> Criteria {
        Criteria::parse(
            include_str!("../../pipelines/tsuchiya2002.criteria.toml"),
            Path::new("case1"),
        )
        .unwrap()
    }

    fn zone(a: f64, b: f64, m: f64) -> Zone {
        Zone {
            start_x_over_h: a,
            end_x_over_h: b,
            min_u_over_u0: m,
            min_at_x_over_h: 0.5 * (a + b),
        }
    }

    fn rec(bubble: Option<Zone>, vortex: Option<Zone>) -> Recirculation {
        Recirculation {
            probe_height_over_h: 0.05,
            zones: bubble.iter().chain(vortex.iter()).cloned().collect(),
            leading_edge_bubble: bubble,
            step_vortex: vortex,
            merged: false,
        }
    }

    /// A Fig. 9-like drift: rising to x/H 2.5, a pit over the last two bins, stable for 0.4 s.
    fn drift() -> Evidence {
        let x: Vec<f64> = (0..30).map(|j| 0.05 + 0.1 * j as f64).collect();
        let s: Vec<f64> = x
            .iter()
            .map(|&x| if x < 2.8 { 0.5 + 0.6 * x / 2.5 } else { 0.6 })
            .collect();
        let smax = s.iter().cloned().fold(0.0, f64::max);
        let norm: Vec<f64> = s.iter().map(|v| v / smax).collect();
        let times = vec![0.8, 0.9, 1.0, 1.1, 1.2];
        let evo = times.iter().map(|_| norm.clone()).collect();
        let n0 = 126_920.0;
        Evidence {
            x_over_h: x,
            s_over_sd: s,
            end_bins: 2,
            evolution_times_s: times,
            evolution_s_over_smax: evo,
            balance: vec![
                BalanceRow {
                    time_s: 0.0,
                    on_roof: n0,
                    airborne: 0.0,
                    removed: 0.0,
                    inserted: 0.0,
                },
                BalanceRow {
                    time_s: 1.2,
                    on_roof: 124_000.0,
                    airborne: 1_000.0,
                    removed: n0 - 125_000.0,
                    inserted: 0.0,
                },
            ],
            max_momentum_imbalance: 1e-15,
            grains_per_particle: 1.0,
            flow_with_snow: Some(rec(Some(zone(0.1, 0.5, -0.1)), Some(zone(2.6, 3.0, -0.05)))),
            flow_without_snow: Some(rec(Some(zone(0.1, 0.8, -0.2)), Some(zone(2.4, 3.0, -0.09)))),
            further_roofs: Vec::new(),
        }
    }

    const CASE1_FILE: &str = include_str!("../../pipelines/tsuchiya2002.criteria.toml");

    /// Case 1's criteria plus one `[[further_roof]]` per (roof, peak window) given.
    fn with_roofs(roofs: &[(usize, &str)]) -> Result<Criteria, crate::scene::SceneError> {
        let extra: String = roofs
            .iter()
            .map(|(k, w)| {
                format!(
                    "[[further_roof]]\nroof = {k}\njudgement = \"required\"\nto_x_over_h = 1.0\n\
                     peak_window_x_over_h = {w}\n"
                )
            })
            .collect();
        Criteria::parse(&format!("{CASE1_FILE}\n{extra}"), Path::new("c.toml"))
    }

    /// A further roof (1.k) passes with a drift rising to its step; fails when the drift falls,
    /// peaks outside the window, begins outside a reach window, is not there (nothing deeper
    /// than S_d) or has no profile; is only shown when reported.
    #[test]
    fn a_further_roof_is_judged_on_its_own_profile() {
        let mut c = with_roofs(&[(1, "[1.5, 2.0]")]).unwrap();
        let x: Vec<f64> = (0..20).map(|j| 0.05 + 0.1 * j as f64).collect();
        // 0.4 + x/H: peak at 1.95, reaching S_d at x/H 0.6.
        let rising: Vec<f64> = x.iter().map(|x| 0.4 + x).collect();
        let verdict = |c: &Criteria, s: Option<Vec<f64>>| {
            let mut e = drift();
            e.further_roofs = s
                .into_iter()
                .map(|s_over_sd| RoofProfile {
                    roof: 1,
                    x_over_h: x.clone(),
                    s_over_sd,
                })
                .collect();
            judge(c, &e).into_iter().find(|v| v.id == "1.1").unwrap()
        };
        let status = |c: &Criteria, s: Option<Vec<f64>>| verdict(c, s).status;
        assert_eq!(status(&c, None), Status::Fail);
        let pass = verdict(&c, Some(rising.clone()));
        assert_eq!(pass.status, Status::Pass, "{}", pass.measured);
        assert!(pass.measured.contains("at x/H 1.95"), "{}", pass.measured);
        let falling = rising.iter().rev().cloned().collect();
        assert_eq!(status(&c, Some(falling)), Status::Fail);
        let mut early = rising.clone();
        early[12] = 9.0;
        assert_eq!(
            status(&c, Some(early.clone())),
            Status::Fail,
            "peak at 1.25"
        );
        c.further_roofs[0].reach_window_x_over_h = Some([0.5, 0.7]);
        let v = verdict(&c, Some(rising.clone()));
        assert_eq!(v.status, Status::Pass, "{}", v.measured);
        assert!(v.measured.contains("from x/H 0.60"), "{}", v.measured);
        c.further_roofs[0].reach_window_x_over_h = Some([1.0, 1.6]);
        assert_eq!(status(&c, Some(rising.clone())), Status::Fail);
        c.further_roofs[0].reach_window_x_over_h = Some([0.0, 2.0]);
        let shallow = rising.iter().map(|s| 0.3 * s).collect();
        assert_eq!(status(&c, Some(shallow)), Status::Fail, "no drift");
        c.further_roofs[0].judgement = Judgement::Report;
        assert_eq!(status(&c, Some(early)), Status::Info);
    }

    /// Roof 0, a roof twice or a reversed window are refused in the file; a roof the scene
    /// lacks by `check_roofs`, naming the file, the key and the count.
    #[test]
    fn further_roofs_are_checked_in_the_file_and_against_the_scene() {
        let e = |r: Result<Criteria, crate::scene::SceneError>| r.unwrap_err().to_string();
        let e0 = e(with_roofs(&[(0, "[1.5, 2.0]")]));
        assert!(
            e0.contains("further_roof[0].roof") && e0.contains("drift roof"),
            "{e0}"
        );
        let e2 = e(with_roofs(&[(1, "[1.5, 2.0]"), (1, "[1.0, 2.0]")]));
        assert!(
            e2.contains("further_roof[1].roof") && e2.contains("once"),
            "{e2}"
        );
        let bad = e(with_roofs(&[(1, "[2.0, 1.5]")]));
        assert!(
            bad.contains("further_roof[0].peak_window_x_over_h") && bad.contains("[2, 1.5]"),
            "{bad}"
        );
        let reach = Criteria::parse(
            &CASE1_FILE.replace(
                "[drift_rise]\n",
                "[drift_rise]\nreach_window_x_over_h = [2.0, 1.0]\n",
            ),
            Path::new("c.toml"),
        );
        let reach = e(reach);
        assert!(
            reach.contains("drift_rise.reach_window_x_over_h"),
            "{reach}"
        );
        let ok = with_roofs(&[(1, "[1.5, 2.0]")]).unwrap();
        assert!(ok.check_roofs(Path::new("c.toml"), 2).is_ok());
        let lacks = ok
            .check_roofs(Path::new("c.toml"), 1)
            .unwrap_err()
            .to_string();
        assert!(
            lacks.contains("c.toml")
                && lacks.contains("further_roof[0].roof")
                && lacks.contains("1 snow-covered"),
            "{lacks}"
        );
    }

    #[test]
    fn a_drift_like_the_paper_passes_every_criterion() {
        let v = judge(&case1(), &drift());
        for x in &v {
            assert_eq!(
                x.status,
                Status::Pass,
                "{} {}: {}",
                x.id,
                x.title,
                x.measured
            );
        }
    }

    #[test]
    fn each_criterion_fails_on_its_own_defect() {
        let c = case1();
        let fails = |e: &Evidence, id: &str| {
            let v = judge(&c, e);
            let x = v.iter().find(|x| x.id == id).unwrap();
            assert_eq!(x.status, Status::Fail, "{id}: {}", x.measured);
            for y in v.iter().filter(|y| y.id != id) {
                assert_eq!(
                    y.status,
                    Status::Pass,
                    "{id} broke {}: {}",
                    y.id,
                    y.measured
                );
            }
        };
        let mut e = drift();
        e.balance[1].removed += 1.0;
        fails(&e, "0");
        // The scheme's own first-order share passes; a hand-over that loses a tenth fails.
        let mut e = drift();
        e.max_momentum_imbalance = 6.5e-3;
        assert_eq!(
            judge(&c, &e).iter().find(|v| v.id == "0").unwrap().status,
            Status::Pass
        );
        let mut e = drift();
        e.max_momentum_imbalance = 0.1;
        fails(&e, "0");
        // (1) falling profile with the peak at the windward edge (the pit stays at the end).
        let mut e = drift();
        let n = e.s_over_sd.len();
        for j in 0..n - 2 {
            e.s_over_sd[j] = 1.1 - 0.2 * e.x_over_h[j];
        }
        fails(&e, "1");
        // (2) no pit: the last bins nearly as deep as the peak.
        let mut e = drift();
        e.s_over_sd[n - 2] = 1.1;
        e.s_over_sd[n - 1] = 1.1;
        fails(&e, "2");
        // (3) still growing: one bin up by 0.1 s_max at 1.1 s and by 0.2 at 1.2 s, so the mean
        // over (1.0, 1.2] s is 0.15 above the one over (0.8, 1.0] s.
        let mut e = drift();
        let k = e.evolution_s_over_smax.len();
        e.evolution_s_over_smax[k - 2][5] += 0.1;
        e.evolution_s_over_smax[k - 1][5] += 0.2;
        fails(&e, "3");
        // (3) by snapshots, one snapshot 8 % off in one bin fails; by window means (two
        // snapshots each here) it moves the mean by 0.04 and passes.
        let mut c3 = case1();
        c3.stable_state.measure = StableMeasure::Snapshot;
        let mut e = drift();
        e.evolution_s_over_smax.last_mut().unwrap()[5] += 0.08;
        let v = judge(&c3, &e);
        assert_eq!(v.iter().find(|v| v.id == "3").unwrap().status, Status::Fail);
        assert_eq!(
            judge(&case1(), &e)
                .iter()
                .find(|v| v.id == "3")
                .unwrap()
                .status,
            Status::Pass
        );
        // (4) 10 % fewer particles on the roof than Table 3 (moved to removed: balance still exact).
        let mut e = drift();
        e.balance[1].on_roof -= 12_472.0;
        e.balance[1].removed += 12_472.0;
        fails(&e, "4");
        // (4) under coarse graining l = 2 the parcels count 8 grains each: 124,000 / 8 parcels
        // pass, the same parcel count read as grains fails.
        let mut e = drift();
        for r in &mut e.balance {
            r.on_roof /= 8.0;
            r.airborne /= 8.0;
            r.removed /= 8.0;
        }
        e.grains_per_particle = 8.0;
        let v = judge(&case1(), &e);
        assert_eq!(v.iter().find(|v| v.id == "4").unwrap().status, Status::Pass);
        e.grains_per_particle = 1.0;
        fails(&e, "4");
        // (5) the vortex with snow stronger than without by more than 0.02 U0.
        let mut e = drift();
        e.flow_with_snow.as_mut().unwrap().step_vortex = Some(zone(2.0, 3.0, -0.12));
        fails(&e, "5");
    }

    #[test]
    fn report_only_criteria_never_fail() {
        let mut c = case1();
        c.drift_rise.judgement = Judgement::Report;
        let mut e = drift();
        e.s_over_sd.reverse();
        let v = judge(&c, &e);
        assert_eq!(v[1].status, Status::Info);
    }
}
