//! The realisation scatter of the paper report: how far two runs of one case differ in s/s_max,
//! the yardstick each case's difference from Case 1 is set against.
//!
//! Two runs of one scene are two realisations when their grains follow other paths: another bed
//! seed, or the same seed under another build whose sums run in another order (the run's bits
//! hold for any thread count and restart, not across builds that reorder a sum), after which
//! the granular flow diverges as any chaotic one does. They are compared at the same simulated
//! end time only: a drift still forming differs from itself later, and that change is not
//! scatter. The yardstick is twice the root mean square of the pairs' L2 (the L2 of s/s_max
//! over the bins both share, `CaseResult::shape_difference`).
//!
//! A report keeps its cases' earlier records in `<report>/realisations/` (one file per run,
//! `<case>@<build>.json`, the record format of `paper_record`); each is paired with every other
//! run of the same case that ends within [`END_TIME_TOLERANCE`] of it.

use super::paper::CaseResult;
use super::paper_record::{self, Recorded};
use std::path::Path;

/// Two end times are the same when they differ by at most this share of the later one (the
/// chains stop on CFD steps, a few 1e-5 s apart).
pub const END_TIME_TOLERANCE: f64 = 0.01;

/// One run of a case: what was read of it and which build wrote it.
#[derive(Clone, Debug)]
pub struct Run {
    pub case: CaseResult,
    /// Short: the build and the date of the record (`35688e8, 2026-12-23`).
    pub made: String,
}

impl Run {
    pub fn of_record(r: &Recorded) -> Run {
        Run {
            case: r.case.clone(),
            made: made(&r.producer, &r.written),
        }
    }
}

/// `snowdrift 0.1.0 (35688e8f9a2f-dirty)` and `2026-12-23T22:39:10Z` -> `35688e8, 2026-12-23`.
pub fn made(producer: &str, written: &str) -> String {
    let build = producer
        .split_once('(')
        .map_or(producer, |(_, b)| b.trim_end_matches(')'));
    let build = build.trim_end_matches("-dirty");
    let short = &build[..build.len().min(7)];
    let day = &written[..written.len().min(10)];
    format!("{short}, {day}")
}

/// Two realisations of one case and their difference.
#[derive(Clone, Debug, PartialEq)]
pub struct Pair {
    pub label: String,
    /// How each run was made.
    pub a: String,
    pub b: String,
    pub t_end_a_s: f64,
    pub t_end_b_s: f64,
    pub l2: f64,
    pub max_bin: f64,
}

/// Every earlier record in `dir` (`*.json`, in name order), refused as a whole on the first bad
/// one: the yardstick must not silently lose a pair.
pub fn load_dir(dir: &Path) -> Result<Vec<Run>, String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut files: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let mut runs = vec![];
    for f in files {
        let r = paper_record::load_file(&f)?;
        if r.case.x_over_h.is_empty() {
            return Err(format!(
                "{}: holds no s/s_max profile (x_over_h is empty): a realisation needs one",
                f.display()
            ));
        }
        runs.push(Run::of_record(&r));
    }
    Ok(runs)
}

fn same_end(a: f64, b: f64) -> bool {
    (a - b).abs() <= END_TIME_TOLERANCE * a.max(b)
}

/// The pairs among `earlier` and `current` (each earlier run against every later-listed run of
/// the same case; two current runs are never paired, as the report holds one per case), and
/// the earlier runs left without a partner, each with why.
pub fn pair_up(earlier: &[Run], current: &[Run]) -> (Vec<Pair>, Vec<String>) {
    let (mut pairs, mut alone) = (vec![], vec![]);
    for (i, a) in earlier.iter().enumerate() {
        let partners = earlier[i + 1..].iter().chain(current);
        let mut found = false;
        let mut ends = vec![];
        for b in partners.filter(|b| b.case.name == a.case.name) {
            // The report's case read from the very record kept here (not yet run again).
            if a.case.t_end_s == b.case.t_end_s && a.case.s_over_smax == b.case.s_over_smax {
                found = true;
                continue;
            }
            if !same_end(a.case.t_end_s, b.case.t_end_s) {
                ends.push(format!("{:.2} s ({})", b.case.t_end_s, b.made));
                continue;
            }
            if let Some((l2, max_bin)) = a.case.shape_difference(&b.case) {
                found = true;
                pairs.push(Pair {
                    label: a.case.label.clone(),
                    a: a.made.clone(),
                    b: b.made.clone(),
                    t_end_a_s: a.case.t_end_s,
                    t_end_b_s: b.case.t_end_s,
                    l2,
                    max_bin,
                });
            }
        }
        // Paired with an earlier-listed run only: not alone.
        let paired_before = earlier[..i]
            .iter()
            .any(|e| e.case.name == a.case.name && same_end(a.case.t_end_s, e.case.t_end_s));
        if !found && !paired_before {
            alone.push(format!(
                "{} ({}, to {:.2} s): {}",
                a.case.label,
                a.made,
                a.case.t_end_s,
                if ends.is_empty() {
                    "no other run of this case".to_string()
                } else {
                    format!("the other runs end at {}", ends.join(", "))
                }
            ));
        }
    }
    (pairs, alone)
}

/// The pair of `--scatter-case`: Case 1 and its run with another bed seed.
#[derive(Clone, Copy, Debug)]
pub struct SeedPair {
    pub l2: f64,
    pub max_bin: f64,
    /// End time of the seed-2 run.
    pub t_end_s: f64,
    /// End time of the Case 1 it was measured against: `None` when that was the Case 1 of the
    /// record's day (a record with no profile carries only its L2).
    pub case1_t_end_s: Option<f64>,
}

/// All the report's realisation pairs, the earlier runs left without one, and the r.m.s. of
/// the pairs' L2.
#[derive(Clone, Debug)]
pub struct Scatter {
    pub pairs: Vec<Pair>,
    pub alone: Vec<String>,
    pub rms: Option<f64>,
}

/// The seed pair first, then the pairs of `earlier` with each other and with the report's
/// `current` cases.
pub fn scatter(seed: Option<SeedPair>, earlier: &[Run], current: &[CaseResult]) -> Scatter {
    let current: Vec<Run> = current
        .iter()
        .map(|c| Run {
            case: c.clone(),
            made: "this report's".into(),
        })
        .collect();
    let (mut pairs, alone) = pair_up(earlier, &current);
    if let Some(s) = seed {
        pairs.insert(
            0,
            Pair {
                label: "Case 1, another bed seed".into(),
                a: "the seed-2 run".into(),
                b: if s.case1_t_end_s.is_some() {
                    "this report's".into()
                } else {
                    "Case 1 of its day (as recorded)".into()
                },
                t_end_a_s: s.t_end_s,
                t_end_b_s: s.case1_t_end_s.unwrap_or(f64::NAN),
                l2: s.l2,
                max_bin: s.max_bin,
            },
        );
    }
    let l2: Vec<f64> = pairs.iter().map(|p| p.l2).collect();
    Scatter {
        rms: rms(&l2),
        pairs,
        alone,
    }
}

impl Scatter {
    /// The report's "Realisation scatter" section ([`section`]).
    pub fn section(&self) -> String {
        section(&self.pairs, &self.alone, self.rms)
    }
}

/// The root mean square of the pairs' L2, `None` without pairs.
pub fn rms(l2: &[f64]) -> Option<f64> {
    (!l2.is_empty()).then(|| (l2.iter().map(|x| x * x).sum::<f64>() / l2.len() as f64).sqrt())
}

/// The report's section: one row per pair, the r.m.s. and the runs not compared.
pub fn section(pairs: &[Pair], alone: &[String], scatter: Option<f64>) -> String {
    let mut md = String::from(
        "\n## Realisation scatter\n\nThe yardstick of the verdicts above: two runs of one case \
         (another bed seed, or the same seed under another build, whose sums run in another \
         order and whose grains then follow other paths) compared at the same simulated end \
         time (lib/validation/realisations.rs). The yardstick is twice the root mean square of \
         the pairs' L2.\n\n| case | run a | run b | t end a / b (s) | L2 | largest bin |\n\
         |---|---|---|---|---|---|\n",
    );
    // A record recovered from a report may lack its end time or largest bin.
    let num = |v: f64, d: usize| {
        if v.is_finite() {
            format!("{v:.d$}")
        } else {
            "-".into()
        }
    };
    for p in pairs {
        md.push_str(&format!(
            "| {} | {} | {} | {} / {} | {:.3} | {} |\n",
            p.label,
            p.a,
            p.b,
            num(p.t_end_a_s, 2),
            num(p.t_end_b_s, 2),
            p.l2,
            num(p.max_bin, 3)
        ));
    }
    if let Some(s) = scatter {
        md.push_str(&format!(
            "\nRoot mean square of the {} pairs' L2: {s:.3}; yardstick {:.3}.\n",
            pairs.len(),
            2.0 * s
        ));
    }
    if !alone.is_empty() {
        md.push_str("\nKept but not compared (no run of the same case ends at the same time):\n\n");
        for a in alone {
            md.push_str(&format!("- {a}\n"));
        }
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(name: &str, made: &str, t_end_s: f64, s: &[f64]) -> Run {
        Run {
            case: CaseResult {
                name: name.into(),
                label: name.into(),
                table: 3,
                case: 1,
                input_mode: 1,
                h0_m: 0.1,
                inflow_per_s: 0.0,
                inlet_speed_m_s: 24.0,
                t_end_s,
                t_stable_s: None,
                x_over_h: (0..s.len()).map(|i| 0.05 + 0.1 * i as f64).collect(),
                s_over_smax: s.to_vec(),
                n0: 1.0,
                n_c: 1.0,
                mean_ke_j: 0.0,
                coupled_wall_s: None,
            },
            made: made.into(),
        }
    }

    #[test]
    fn runs_of_one_case_pair_only_at_the_same_end_time() {
        let earlier = [
            run("c1", "old", 2.0001, &[0.0, 0.5, 1.0, 0.8]),
            run("c1", "new, extended", 2.0003, &[0.0, 0.3, 1.0, 0.8]),
            run("h050", "old", 3.0, &[0.2, 0.4, 1.0, 0.9]),
        ];
        let current = [
            run("c1", "new", 1.6007, &[0.1, 0.5, 1.0, 0.8]),
            run("h050", "new", 3.00007, &[0.2, 0.4, 0.6, 0.9]),
        ];
        let (pairs, alone) = pair_up(&earlier, &current);
        assert_eq!(pairs.len(), 2, "{pairs:?}");
        // c1 old against its extended twin: one bin differs by 0.2 of four.
        assert_eq!(
            (pairs[0].a.as_str(), pairs[0].b.as_str()),
            ("old", "new, extended")
        );
        assert!((pairs[0].l2 - (0.2f64 * 0.2 / 4.0).sqrt()).abs() < 1e-12);
        assert!((pairs[0].max_bin - 0.2).abs() < 1e-12);
        // h050 against the current run: 0.4 in one bin of four.
        assert!((pairs[1].l2 - 0.2).abs() < 1e-12, "{}", pairs[1].l2);
        assert!(alone.is_empty(), "{alone:?}");
        let s = rms(&[pairs[0].l2, pairs[1].l2]).unwrap();
        assert!((s - ((0.01 + 0.04) / 2.0f64).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn a_record_kept_before_its_case_ran_again_is_not_paired_with_itself() {
        let earlier = [run("c3", "old", 20.8, &[0.0, 0.2, 1.0])];
        let current = [run("c3", "old, from its record", 20.8, &[0.0, 0.2, 1.0])];
        let (pairs, alone) = pair_up(&earlier, &current);
        assert!(pairs.is_empty() && alone.is_empty(), "{pairs:?} {alone:?}");
    }

    #[test]
    fn a_run_with_no_twin_at_its_end_time_is_listed_with_the_others_ends() {
        let earlier = [run("c1", "old", 2.0, &[0.0, 1.0])];
        let current = [run("c1", "new", 1.6, &[0.0, 1.0])];
        let (pairs, alone) = pair_up(&earlier, &current);
        assert!(pairs.is_empty());
        assert_eq!(alone.len(), 1);
        assert!(alone[0].contains("1.60 s (new)"), "{}", alone[0]);
        let md = section(&pairs, &alone, rms(&[]));
        assert!(
            md.contains("not compared") && !md.contains("Root mean square"),
            "{md}"
        );
    }

    #[test]
    fn a_bad_record_in_the_folder_is_refused_naming_the_file_and_key() {
        let dir = std::env::temp_dir().join(format!("realisations-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("case@x.json");
        std::fs::write(&f, r#"{"name": "tsuchiya2002-cg2", "t_end_s": 2.0}"#).unwrap();
        let e = load_dir(&dir).unwrap_err();
        assert!(e.contains("case@x.json") && e.contains("scene"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_build_and_day_are_shortened_from_the_record() {
        assert_eq!(
            made(
                "snowdrift 0.1.0 (35688e8f9a2f-dirty)",
                "2026-12-23T22:39:10Z"
            ),
            "35688e8, 2026-12-23"
        );
    }
}
