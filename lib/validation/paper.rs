//! The paper's set of cases (Table 3 Cases 1-4 and Table 4; Sect. 4.5-4.6, issue 26): the
//! Fig. 11 and Fig. 12 charts, a table per case and the verdicts against the paper's
//! statements, read from each case's validate chain (its scene, `profile/` and
//! `run/diagnostics.csv`) and the published rows of `data/reference/zhao2016_cases.csv`.
//!
//! Counts are compared per Table 3's 0.011 m slab: a run's parcels times the grains per parcel
//! (l^3), times 0.011 m over its own span. Shapes are compared as s/s_max (Figs. 11-12 plot it,
//! and the inflow-only cases have no initial depth to scale by). T_N is Eq. (27) for Case 1's
//! storm, 100 mm in 24 h (`calibration::scenario`), with n_tN from Case 1's bed (n0 / h0).

use crate::calibration::equations::{inequality_30, lambda_n, t_n, Inequality30};
use crate::calibration::scenario::Snowfall;
use crate::diagnostics::window_mean;
use crate::pareto::compare::read_json;
use crate::report::{
    csv_columns, csv_text, write_line_chart, LegendCorner, LineChart, Series, SeriesKind,
};
use crate::scene::Scene;
use std::path::{Path, PathBuf};

/// The slab Table 3's counts are given for [m] (`calibration::table3`).
pub const TABLE3_SPAN_M: f64 = 0.011;
/// The share of a run over which its mean particle kinetic energy is averaged.
const KE_WINDOW_FRACTION: f64 = 0.2;

/// One published row of Tables 3-4.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PaperRow {
    pub table: u8,
    pub case: u8,
    pub n_c: Option<f64>,
    pub t0_s: Option<f64>,
    pub t_n_h: Option<f64>,
}

/// Read `data/reference/zhao2016_cases.csv` (`-` for a value not given).
pub fn paper_rows(path: &Path) -> Result<Vec<PaperRow>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty());
    let header: Vec<&str> = lines.next().ok_or("empty table")?.split(',').collect();
    let col = |n: &str| {
        header
            .iter()
            .position(|h| *h == n)
            .ok_or_else(|| format!("{}: no column {n}", path.display()))
    };
    let (it, ic, inc, it0, itn) = (
        col("table")?,
        col("case")?,
        col("nC")?,
        col("t0_s")?,
        col("TN_h")?,
    );
    let mut rows = vec![];
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let num = |k: usize| f.get(k).and_then(|v| v.trim().parse::<f64>().ok());
        rows.push(PaperRow {
            table: num(it).ok_or_else(|| format!("{}: bad table in {l}", path.display()))? as u8,
            case: num(ic).ok_or_else(|| format!("{}: bad case in {l}", path.display()))? as u8,
            n_c: num(inc),
            t0_s: num(it0),
            t_n_h: num(itn),
        });
    }
    Ok(rows)
}

/// (table, case, label) of a pipelines scene name, without its `-cg2`.
pub fn paper_case(name: &str) -> Option<(u8, u8, &'static str)> {
    match name.trim_end_matches("-cg2") {
        "tsuchiya2002" => Some((3, 1, "Case 1")),
        // Its second realisation (another particle seed): the yardstick of shape differences.
        "tsuchiya2002-seed2" => Some((3, 1, "Case 1, seed 2")),
        "zhao2016-case2" => Some((3, 2, "Case 2")),
        "zhao2016-case3" => Some((3, 3, "Case 3")),
        "zhao2016-case4" => Some((3, 4, "Case 4")),
        "zhao2016-table4-h075" => Some((4, 2, "Table 4, h0 0.075 m")),
        "zhao2016-table4-h050" => Some((4, 3, "Table 4, h0 0.05 m")),
        _ => None,
    }
}

/// What the report reads of one case's chain.
#[derive(Clone, Debug)]
pub struct CaseResult {
    pub name: String,
    pub label: String,
    pub table: u8,
    pub case: u8,
    pub input_mode: u8,
    pub h0_m: f64,
    /// Inflow [grains/s per 0.011 m slab].
    pub inflow_per_s: f64,
    /// The scene's inlet reference speed v_b [m/s] (the paper's, for its cases).
    pub inlet_speed_m_s: f64,
    pub t_end_s: f64,
    pub t_stable_s: Option<f64>,
    pub x_over_h: Vec<f64>,
    pub s_over_smax: Vec<f64>,
    /// Grains per 0.011 m slab on the roof at the start and at the end.
    pub n0: f64,
    pub n_c: f64,
    pub mean_ke_j: f64,
    /// Wall time of the coupled run over all its invocations [s] (`run/cost.tsv`), if logged.
    pub coupled_wall_s: Option<f64>,
}

/// The named columns of the CSV file at `path`.
fn columns(path: &Path, names: &[&str]) -> Result<Vec<Vec<f64>>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    csv_columns(&text, names).map_err(|e| format!("{}: {e}", path.display()))
}

impl CaseResult {
    /// The case of the scene at `scene_path`, with what the scene says (its table and case,
    /// input mode, initial depth and inflow) and nothing measured yet.
    pub fn of_scene(scene_path: &Path) -> Result<Self, String> {
        let scene = Scene::load(scene_path).map_err(|e| e.to_string())?.scene;
        Self::of_loaded(scene_path, &scene)
    }

    /// [`Self::of_scene`] for a scene already loaded from `scene_path`.
    fn of_loaded(scene_path: &Path, scene: &Scene) -> Result<Self, String> {
        let name = scene_path
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        let (table, case, label) = paper_case(&name)
            .ok_or_else(|| format!("{}: not one of the paper's cases", scene_path.display()))?;
        let mode = scene.couple.input_mode;
        Ok(CaseResult {
            name,
            label: label.into(),
            table,
            case,
            input_mode: mode,
            h0_m: scene.settle.initial_depth_m,
            inflow_per_s: if mode == 1 {
                0.0
            } else {
                scene.couple.inflow_rate_per_s * TABLE3_SPAN_M / scene.geometry.span_m
            },
            inlet_speed_m_s: scene.inlet.reference_speed_m_s,
            t_end_s: f64::NAN,
            t_stable_s: None,
            x_over_h: vec![],
            s_over_smax: vec![],
            n0: f64::NAN,
            n_c: f64::NAN,
            mean_ke_j: f64::NAN,
            coupled_wall_s: None,
        })
    }

    /// Read the chain of `scene` from `out` (`profile/`, `run/diagnostics.csv`).
    pub fn read(scene_path: &Path, out: &Path) -> Result<Self, String> {
        let scene = Scene::load(scene_path).map_err(|e| e.to_string())?.scene;
        let mut c = Self::of_loaded(scene_path, &scene)?;
        let csv = out.join("profile/profile.csv");
        if !csv.exists() {
            // A coupled run that ended without a profile: say what it left on the roof.
            let ended = out.join("run/diagnostics.csv");
            if let Some(last) = std::fs::read_to_string(&ended)
                .ok()
                .and_then(|t| last_balance(&t))
            {
                // A run still going (or stopped, to be resumed) says how far it got.
                if !out.join("run/done").exists() {
                    return Err(format!(
                        "coupled run not finished: reached t = {:.3} s of {:.2} s (the scene's \
                         end; the criteria may stop it sooner), {:.0} on the roof, {:.0} \
                         airborne (last row of {}); `make paper` resumes it",
                        last[0],
                        scene.couple.end_time_s,
                        last[1],
                        last[2],
                        ended.display()
                    ));
                }
                return Err(format!(
                    "ran to t = {:.2} s but left no drift to profile: {:.0} on the roof, {:.0} \
                     airborne, {:.0} removed of {:.0} inserted (last row of {})",
                    last[0],
                    last[1],
                    last[2],
                    last[3],
                    last[4],
                    ended.display()
                ));
            }
            // The first coupled segment writes its diagnostics only when it ends: until then its
            // newest checkpoint says how far it got.
            if let Some(t) = newest_checkpoint_time(&out.join("run")) {
                return Err(format!(
                    "coupled run in its first segment: its newest checkpoint is at t = {t:.3} s \
                     of {:.2} s (the scene's end; the criteria may run it on), in {}; `make \
                     paper` resumes it",
                    scene.couple.end_time_s,
                    out.join("run").display()
                ));
            }
            return Err(format!("not run yet (no {})", csv.display()));
        }
        let [x_over_h, s]: [Vec<f64>; 2] = columns(&csv, &["x_over_h", "s_m"])?
            .try_into()
            .expect("two columns asked, two read");
        let smax = s.iter().cloned().fold(0.0, f64::max);
        if !(smax > 0.0) {
            return Err(format!("{}: no snow on the roof", csv.display()));
        }
        c.t_stable_s = read_json(&out.join("profile/metrics.json"))?
            .pointer("/stable/t_stable_s")
            .and_then(|v| v.as_f64());
        let dpath = out.join("run/diagnostics.csv");
        let [t, on_roof, ke]: [Vec<f64>; 3] =
            columns(&dpath, &["time", "particles_on_roof", "ke_mean_j"])?
                .try_into()
                .expect("three columns asked, three read");
        if t.is_empty() {
            return Err(format!("{}: no rows", dpath.display()));
        }
        let l = scene.dem.coarse_grain_factor;
        let per_slab = l * l * l * TABLE3_SPAN_M / scene.geometry.span_m;
        c.t_end_s = t[t.len() - 1];
        c.x_over_h = x_over_h;
        c.s_over_smax = s.iter().map(|v| v / smax).collect();
        c.n0 = on_roof[0] * per_slab;
        c.n_c = on_roof[on_roof.len() - 1] * per_slab;
        c.mean_ke_j = window_mean(&t, &ke, KE_WINDOW_FRACTION).unwrap_or(f64::NAN);
        let cost = crate::diagnostics::cost::read(&out.join("run"));
        c.coupled_wall_s = (!cost.is_empty()).then(|| cost.iter().map(|r| r.wall_s).sum());
        Ok(c)
    }

    /// Least-squares slope of s/s_max over x/H in [0, `to`] [1/H] (Fig. 12's gradient).
    pub fn slope_to(&self, to: f64) -> f64 {
        let (x, y): (Vec<f64>, Vec<f64>) = self
            .x_over_h
            .iter()
            .zip(&self.s_over_smax)
            .filter(|(x, _)| **x <= to)
            .map(|(a, b)| (*a, *b))
            .unzip();
        if x.len() < 2 {
            return f64::NAN;
        }
        super::judge::slope(&x, &y)
    }

    /// (x/H, this s/s_max minus `other`'s) over the bins they share.
    fn bin_differences<'a>(
        &'a self,
        other: &'a CaseResult,
    ) -> impl Iterator<Item = (f64, f64)> + 'a {
        self.x_over_h
            .iter()
            .zip(&self.s_over_smax)
            .filter_map(|(x, s)| {
                let j = other.x_over_h.iter().position(|c| (c - x).abs() < 1e-6)?;
                Some((*x, s - other.s_over_smax[j]))
            })
    }

    /// (L2, largest bin) of s/s_max against `other` over the bins they share.
    pub fn shape_difference(&self, other: &CaseResult) -> Option<(f64, f64)> {
        let (mut sum, mut n, mut max) = (0.0, 0usize, 0.0f64);
        for (_, d) in self.bin_differences(other) {
            sum += d * d;
            n += 1;
            max = max.max(d.abs());
        }
        (n > 0).then(|| ((sum / n as f64).sqrt(), max))
    }

    /// Where s/s_max differs most from `other`'s: (x/H of the bin, this minus other).
    pub fn largest_difference_at(&self, other: &CaseResult) -> Option<(f64, f64)> {
        self.bin_differences(other)
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
    }
}

/// The calibration of one case under Case 1's storm.
#[derive(Clone, Copy, Debug)]
pub struct Storm {
    pub t_n_h: f64,
    pub inequality: Option<Inequality30>,
}

/// Eqs. (27)-(30) for `c` with `grains_per_m_depth` (Case 1's n0 / h0, per 0.011 m slab).
pub fn storm(c: &CaseResult, grains_per_m_depth: f64) -> Result<Storm, String> {
    let storm = Snowfall::cma_snowstorm_case1();
    let n_tn = storm
        .natural_rate_per_s(grains_per_m_depth)
        .map_err(|e| e.to_string())?;
    let tn = t_n(c.n_c, n_tn).map_err(|e| e.to_string())?;
    let inequality = (c.inflow_per_s > 0.0)
        .then(|| inequality_30(c.t_end_s, lambda_n(n_tn, c.inflow_per_s), tn));
    Ok(Storm {
        t_n_h: tn / 3600.0,
        inequality,
    })
}

/// Where the report's files went.
pub struct PaperReport {
    pub files: Vec<PathBuf>,
    pub markdown: String,
}

fn shape_chart(title: &str, cases: &[&CaseResult], stem: &Path) -> Result<Vec<PathBuf>, String> {
    let mut chart = LineChart::new(title, "x/H", "s/s_max");
    chart.legend = LegendCorner::UpperLeft;
    chart.y_range = Some((0.0, 1.05));
    for c in cases {
        chart.series.push(Series::new(
            &format!("{} (t = {:.2} s)", c.label, c.t_end_s),
            c.x_over_h.clone(),
            c.s_over_smax.clone(),
            SeriesKind::Line,
        ));
    }
    let w = write_line_chart(&chart, stem).map_err(|e| e.to_string())?;
    Ok(vec![w.svg, w.png])
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |v| format!("{v:.digits$}"))
}

/// What the report is made of besides the cases themselves.
#[derive(Default)]
pub struct ReportInputs<'a> {
    /// The s/s_max L2 between two realisations of a case, if measured: of one pair, or the
    /// root mean square of `scatter_pairs` pairs (`realisations`).
    pub scatter: Option<f64>,
    pub scatter_pairs: usize,
    /// Cases not in the report yet, and why.
    pub missing: &'a [String],
    /// Where the figures of cases not read from their chain came from (their records).
    pub sources: &'a [String],
    /// Sections written after the verdicts (the wind compensation's,
    /// `paper_compensation::section`), markdown.
    pub appendix: &'a str,
}

/// Write report.md, cases.csv, fig11 and fig12 into `out`. `cases` must hold Case 1.
pub fn write(
    cases: &[CaseResult],
    rows: &[PaperRow],
    inputs: &ReportInputs,
    title: &str,
    out: &Path,
) -> Result<PaperReport, String> {
    let ReportInputs {
        scatter,
        scatter_pairs,
        missing,
        sources,
        appendix,
    } = *inputs;
    let case1 = cases
        .iter()
        .find(|c| c.table == 3 && c.case == 1)
        .ok_or("the set needs Case 1: T_N and every comparison are against it")?;
    if !(case1.h0_m > 0.0 && case1.n0 > 0.0) {
        return Err("Case 1 has no initial bed to give n_tN".into());
    }
    let per_m = case1.n0 / case1.h0_m;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let row = |c: &CaseResult| {
        rows.iter()
            .find(|r| r.table == c.table && r.case == c.case)
            .cloned()
            .unwrap_or_default()
    };
    // Cases of Table 3, then Table 4's two (Case 1 is Table 4's h0 = 0.1 m).
    let t3: Vec<&CaseResult> = cases.iter().filter(|c| c.table == 3).collect();
    let mut t4: Vec<&CaseResult> = cases.iter().filter(|c| c.table == 4).collect();
    t4.push(case1);
    t4.sort_by(|a, b| a.h0_m.partial_cmp(&b.h0_m).unwrap());
    let mut files = shape_chart(
        &format!("{title}: Fig. 11, the final s/s_max of Table 3's cases"),
        &t3,
        &out.join("fig11"),
    )?;
    files.extend(shape_chart(
        &format!("{title}: Fig. 12, Table 4's particle numbers"),
        &t4,
        &out.join("fig12"),
    )?);

    let limit = scatter.map_or(0.15, |s| 2.0 * s);
    let mut md = format!(
        "# {title}\n\nThe paper's Sections 4.5-4.6 (`make paper`): each case's validate chain, its \
         final s/s_max against Case 1's, its particles on the roof against Table 3's n_C (per \
         0.011 m slab), its mean particle kinetic energy (principle 3, over the last {:.0} % of \
         the run) and its physical time T_N for Case 1's storm, 100 mm in 24 h (Eq. 27, n_tN from \
         Case 1's n0 / h0 = {per_m:.0} grains per m), with inequality (30) where there is inflow.\n\n\
         ![Fig. 11](fig11.png)\n\n![Fig. 12](fig12.png)\n\n",
        100.0 * KE_WINDOW_FRACTION
    );
    md.push_str(
        "| case | t end (s) | stable from (s) | paper t0 (s) | on roof | paper n_C | mean KE (J) | T_N (h) | paper T_N (h) | ineq. (30): T_C vs lambda T_N (s) | L2 / largest bin vs Case 1 | coupled run wall (h) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut csv_rows = vec![];
    let mut verdicts = vec![];
    for c in cases {
        let r = row(c);
        let st = storm(c, per_m)?;
        let diff = (!std::ptr::eq(c, case1))
            .then(|| c.shape_difference(case1))
            .flatten();
        let ineq = st.inequality.map_or("-".into(), |i| {
            format!(
                "{:.2} vs {:.2}: {} ({:+.0} %)",
                i.t_c_s,
                i.lambda_n_t_n_s,
                if i.holds { "holds" } else { "fails" },
                100.0 * i.margin_fraction
            )
        });
        md.push_str(&format!(
            "| {} | {:.2} | {} | {} | {:.0} | {} | {:.3e} | {:.1} | {} | {ineq} | {} | {} |\n",
            c.label,
            c.t_end_s,
            opt(c.t_stable_s, 2),
            opt(r.t0_s, 1),
            c.n_c,
            opt(r.n_c, 0),
            c.mean_ke_j,
            st.t_n_h,
            opt(r.t_n_h, 0),
            diff.map_or("reference".into(), |(l2, mx)| format!("{l2:.3} / {mx:.3}")),
            opt(c.coupled_wall_s.map(|s| s / 3600.0), 2),
        ));
        csv_rows.push(vec![
            c.name.clone(),
            format!("{:.4}", c.t_end_s),
            opt(c.t_stable_s, 4),
            format!("{:.0}", c.n_c),
            format!("{:.6e}", c.mean_ke_j),
            format!("{:.3}", st.t_n_h),
            st.inequality
                .map_or(String::new(), |i| format!("{:.4}", i.margin_fraction)),
            diff.map_or(String::new(), |d| format!("{:.4}", d.0)),
            diff.map_or(String::new(), |d| format!("{:.4}", d.1)),
            format!("{:.4}", c.slope_to(2.5)),
            c.coupled_wall_s
                .map_or(String::new(), |s| format!("{s:.0}")),
        ]);
        // Verdicts against the paper's statements (Sect. 4.5).
        if let Some(tn) = r.t_n_h {
            let ratio = st.t_n_h / tn;
            verdicts.push(format!(
                "- {}: T_N {:.1} h against the paper's {tn:.0} h ({ratio:.2} times): {}.",
                c.label,
                st.t_n_h,
                if (0.1..=10.0).contains(&ratio) {
                    "the same order"
                } else {
                    "not the same order"
                }
            ));
        }
        if let Some((l2, _)) = diff {
            let within = l2 <= limit;
            let yard = scatter.map_or(
                "0.15, as no second realisation of Case 1 was given".into(),
                |s| {
                    if scatter_pairs > 1 {
                        format!(
                            "twice the {s:.3} r.m.s. between two realisations of a case, over \
                             {scatter_pairs} pairs (Realisation scatter, below)"
                        )
                    } else {
                        format!("twice the {s:.3} between two realisations of Case 1")
                    }
                },
            );
            let claim = match (c.table, c.case) {
                (3, 2) => "the stable form is basically identical to Case 1's",
                (3, _) => "the form is similar to Case 1's",
                _ => "the form keeps Case 1's shape",
            };
            // By how much, where, and the likely reason the report can see.
            let at = c.largest_difference_at(case1).filter(|_| !within).map_or(
                String::new(),
                |(x, d)| {
                    format!(
                        " (s/s_max {} than Case 1's by up to {:.2}, at x/H {x:.2})",
                        if d > 0.0 { "higher" } else { "lower" },
                        d.abs()
                    )
                },
            );
            // A run shorter than inequality (30) asks has not yet received the storm's grains.
            let why = match st.inequality {
                Some(i) if !within && !i.holds => format!(
                    "; inequality (30) fails for it ({:.2} s against {:.2} s{}): by its end the \
                     inflow had brought at most {:.0} of the {:.0} grains on the roof, so {}, a \
                     likely reason",
                    i.t_c_s,
                    i.lambda_n_t_n_s,
                    r.t0_s
                        .filter(|t0| *t0 < i.lambda_n_t_n_s)
                        .map_or(String::new(), |t0| format!(
                            ", as the paper's own {t0:.1} s does"
                        )),
                    c.inflow_per_s * c.t_end_s,
                    c.n_c,
                    if c.h0_m > 0.0 {
                        "its form is still mostly its reworked initial bed"
                    } else {
                        "the roof has not yet received the storm's grains"
                    }
                ),
                _ if within => String::new(),
                // A form still changing at its cap is not yet the stable form.
                _ if c.t_stable_s.is_none() => format!(
                    "; it was not stable by its end at {:.2} s (criterion 3), so its form was \
                     still changing, a likely reason",
                    c.t_end_s
                ),
                // Inflow only: nothing to rework, the roof holds the inflow's own deposit.
                _ if c.input_mode == 3 && case1.input_mode == 1 => {
                    "; it has no initial bed: what lies on the roof is where the inflow's grains \
                     came to rest, not Case 1's bed reworked by the wind, a likely reason"
                        .to_string()
                }
                _ => String::new(),
            };
            verdicts.push(format!(
                "- {}: the paper says {claim}; L2 of s/s_max {l2:.3} against {limit:.3} ({yard}): {}{at}{why}.",
                c.label,
                if within { "agrees" } else { "does not agree" }
            ));
        }
    }
    // Sect. 4.5: the inflow-only Cases 3 and 4 reach forms similar to each other.
    let of_case = |k: u8| cases.iter().find(|c| c.table == 3 && c.case == k);
    if let (Some(c3), Some(c4)) = (of_case(3), of_case(4)) {
        if let Some((l2, mx)) = c4.shape_difference(c3) {
            verdicts.push(format!(
                "- Cases 3 and 4: the paper finds the two inflow-only forms similar; L2 of s/s_max \
                 between them {l2:.3} (largest bin {mx:.3}) against {limit:.3}: {}.",
                if l2 <= limit { "agrees" } else { "does not agree" }
            ));
        }
    }
    // Fig. 12: the gradient of s/s_max over x/H 0-2.5 becomes gentler as particles increase.
    let slopes: Vec<String> = t4
        .iter()
        .map(|c| format!("h0 {:.3} m: {:+.3} per H", c.h0_m, c.slope_to(2.5)))
        .collect();
    let gentler = t4
        .windows(2)
        .all(|w| w[1].slope_to(2.5) <= w[0].slope_to(2.5));
    verdicts.push(format!(
        "- Table 4 (Fig. 12): the paper says the gradient becomes gentler as the particles \
         increase; slope of s/s_max over x/H 0-2.5 {}: {}.",
        slopes.join(", "),
        if t4.len() < 3 {
            "not judged, a case is missing"
        } else if gentler {
            "agrees"
        } else {
            "does not agree"
        }
    ));
    md.push_str("\n## Verdicts\n\n");
    md.push_str(&verdicts.join("\n"));
    md.push('\n');
    md.push_str(appendix);
    if !sources.is_empty() {
        md.push_str(
            "\n## Cases read from their records\n\nTheir chains' folders are not on this machine; \
             the figures are those the report read when the record was written.\n\n",
        );
        for s in sources {
            md.push_str(&format!("- {s}\n"));
        }
    }
    if !missing.is_empty() {
        md.push_str("\n## Not in this report yet\n\n");
        for m in missing {
            md.push_str(&format!("- {m}\n"));
        }
    }
    let mdp = out.join("report.md");
    std::fs::write(&mdp, &md).map_err(|e| format!("{}: {e}", mdp.display()))?;
    let csvp = out.join("cases.csv");
    let header = [
        "case",
        "t_end_s",
        "t_stable_s",
        "grains_on_roof_per_0.011m",
        "mean_ke_j",
        "t_n_h",
        "inequality30_margin",
        "l2_vs_case1",
        "max_bin_vs_case1",
        "slope_0_2.5",
        "coupled_wall_s",
    ];
    std::fs::write(&csvp, csv_text(&[], &header, csv_rows))
        .map_err(|e| format!("{}: {e}", csvp.display()))?;
    files.push(mdp);
    files.push(csvp);
    Ok(PaperReport {
        files,
        markdown: md,
    })
}

/// The last row of diagnostics.csv as (time, on roof, airborne, removed, inserted), by the
/// header's names.
fn last_balance(text: &str) -> Option<[f64; 5]> {
    let cols = crate::report::csv_columns(
        text,
        &[
            "time",
            "particles_on_roof",
            "particles_airborne",
            "particles_removed",
            "particles_inserted",
        ],
    )
    .ok()?;
    let last = cols[0].len().checked_sub(1)?;
    Some(std::array::from_fn(|c| cols[c][last]))
}

/// Simulated time of the newest coupled-run checkpoint in `dir`, if one opens.
fn newest_checkpoint_time(dir: &Path) -> Option<f64> {
    use crate::checkpoint::{latest_in, CheckpointReader, Clock, Stage};
    let p = latest_in(dir, "ckpt")?;
    let r = CheckpointReader::open(&p, &[Stage::Couple]).ok()?;
    r.restore::<Clock>().ok().map(|c| c.time_s)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_last_balance_row_is_read_past_comments_and_the_header() {
        let text = "# comment\ntime [s],particles_on_roof [1],particles_airborne [1],particles_removed [1],particles_inserted [1],ke\n\
                    0.0,0,0,0,0,0\n19.8,13,1628,20858,22499,1e-6\n";
        assert_eq!(
            super::last_balance(text),
            Some([19.8, 13.0, 1628.0, 20858.0, 22499.0])
        );
        assert_eq!(super::last_balance("# only a comment\n"), None);
    }
}
