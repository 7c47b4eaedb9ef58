//! Every shipped criteria file (`pipelines/*.criteria.toml`) can fail: a drift like the paper's
//! passes each of its criteria, and a drift broken in one respect fails the criterion that
//! judges it, wherever that criterion is required (issue 26).

use snowdrift::profile::recirculation::{Recirculation, Zone};
use snowdrift::validation::criteria::{Criteria, Judgement};
use snowdrift::validation::judge::{judge, BalanceRow, Evidence, RoofProfile, Status};
use std::path::{Path, PathBuf};

fn criteria_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".criteria.toml"))
        .collect();
    v.sort();
    v
}

fn zone(a: f64, b: f64, m: f64) -> Zone {
    Zone {
        start_x_over_h: a,
        end_x_over_h: b,
        min_u_over_u0: m,
        min_at_x_over_h: 0.5 * (a + b),
    }
}

fn rec(vortex_min_u: f64) -> Recirculation {
    let (bubble, vortex) = (zone(0.1, 0.5, -0.1), zone(2.5, 3.0, vortex_min_u));
    Recirculation {
        probe_height_over_h: 0.05,
        zones: vec![bubble.clone(), vortex.clone()],
        leading_edge_bubble: Some(bubble),
        step_vortex: Some(vortex),
        merged: false,
    }
}

/// A Fig. 9-like drift for criteria `c`: rising to x/H 2.5, a pit of 0.5 S_d over the last two
/// bins, the same form over three of the file's stable windows, the file's count on the roof.
fn drift(c: &Criteria) -> Evidence {
    let x: Vec<f64> = (0..30).map(|j| 0.05 + 0.1 * j as f64).collect();
    let s: Vec<f64> = x
        .iter()
        .map(|&x| if x < 2.8 { 0.5 + 0.6 * x / 2.5 } else { 0.6 })
        .collect();
    let smax = s.iter().cloned().fold(0.0, f64::max);
    let norm: Vec<f64> = s.iter().map(|v| v / smax).collect();
    let w = c.stable_state.window_s;
    let t0 = c.stable_state.paper_time_s;
    let times: Vec<f64> = (0..=30).map(|k| t0 + 0.1 * w * k as f64).collect();
    let evo = times.iter().map(|_| norm.clone()).collect();
    let on_roof = c.particles_on_roof.expected.unwrap_or(100_000) as f64;
    let t_end = *times.last().unwrap();
    Evidence {
        x_over_h: x,
        s_over_sd: s,
        end_bins: 2,
        evolution_times_s: times,
        evolution_s_over_smax: evo,
        balance: vec![
            BalanceRow {
                time_s: 0.0,
                on_roof: on_roof + 2_000.0,
                airborne: 0.0,
                removed: 0.0,
                inserted: 0.0,
            },
            BalanceRow {
                time_s: t_end,
                on_roof,
                airborne: 1_000.0,
                removed: 1_000.0,
                inserted: 0.0,
            },
        ],
        grains_per_particle: 1.0,
        max_momentum_imbalance: 1e-3,
        flow_with_snow: Some(rec(-0.05)),
        flow_without_snow: Some(rec(-0.09)),
        further_roofs: c.further_roofs.iter().map(further_drift).collect(),
    }
}

/// A further roof's drift for its criterion: rising from the windward edge to the middle of
/// the peak window, then level to the window's end.
fn further_drift(f: &snowdrift::validation::criteria::FurtherRoof) -> RoofProfile {
    let [a, b] = f.peak_window_x_over_h;
    let mid = 0.5 * (a + b);
    let x: Vec<f64> = (0..)
        .map(|j| 0.05 + 0.1 * j as f64)
        .take_while(|x| *x < b)
        .collect();
    let s = x
        .iter()
        .map(|&x| 0.5 + 0.6 * x.min(mid) / mid - 0.01 * (x - mid).max(0.0))
        .collect();
    RoofProfile {
        roof: f.roof,
        x_over_h: x,
        s_over_sd: s,
    }
}

fn status(c: &Criteria, e: &Evidence, id: &str) -> Status {
    judge(c, e).into_iter().find(|v| v.id == id).unwrap().status
}

#[test]
fn every_criteria_file_passes_a_paper_like_drift_and_fails_a_broken_one() {
    let files = criteria_files();
    assert!(files.len() >= 12, "{files:?}");
    for f in &files {
        let c = Criteria::load(f).unwrap();
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        let good = drift(&c);
        for v in judge(&c, &good) {
            assert_ne!(v.status, Status::Fail, "{name} ({}): {}", v.id, v.measured);
        }
        // One defect per criterion, with the judgement each file gives it.
        let mut flat = good.clone();
        let n = flat.s_over_sd.len();
        flat.s_over_sd = (0..n).map(|j| 1.0 - 0.02 * j as f64).collect();
        let mut no_pit = good.clone();
        let peak = no_pit.s_over_sd.iter().cloned().fold(0.0, f64::max);
        no_pit.s_over_sd[n - 2] = peak;
        no_pit.s_over_sd[n - 1] = peak;
        let mut growing = good.clone();
        for (k, p) in growing.evolution_s_over_smax.iter_mut().enumerate() {
            for (j, v) in p.iter_mut().enumerate() {
                if j < 15 {
                    *v *= 1.0 - 0.02 * k as f64;
                }
            }
        }
        let mut few = good.clone();
        let last = few.balance.len() - 1;
        few.balance[last].on_roof *= 0.8;
        few.balance[last].removed += 0.2 * good.balance[last].on_roof;
        let mut stronger = good.clone();
        stronger.flow_with_snow = Some(rec(-0.2));
        let cases: [(&str, Judgement, &Evidence); 5] = [
            ("1", c.drift_rise.judgement, &flat),
            ("2", c.end_pit.judgement, &no_pit),
            ("3", c.stable_state.judgement, &growing),
            ("4", c.particles_on_roof.judgement, &few),
            ("5", c.flow.judgement, &stronger),
        ];
        let mut failed = Vec::new();
        for (id, j, e) in cases {
            let s = status(&c, e, id);
            let published = id != "4" || c.particles_on_roof.expected.is_some();
            if j == Judgement::Required && published {
                assert_eq!(s, Status::Fail, "{name}: criterion {id} did not fail");
                failed.push(id);
            } else {
                assert_eq!(s, Status::Info, "{name}: criterion {id} is reported only");
            }
            assert_eq!(
                status(&c, e, "0"),
                Status::Pass,
                "{name}: {id}'s defect broke (0)"
            );
        }
        // A drift deeper than S_d from the windward edge (the same rise and peak, 0.6 S_d
        // deeper) begins at the edge: outside a reach window inside the roof.
        if let Some([lo, _]) = c.drift_rise.reach_window_x_over_h.filter(|w| w[0] > 0.0) {
            let mut long = good.clone();
            long.s_over_sd.iter_mut().for_each(|s| *s += 0.6);
            let want = match c.drift_rise.judgement {
                Judgement::Required => Status::Fail,
                Judgement::Report => Status::Info,
            };
            assert_eq!(
                status(&c, &long, "1"),
                want,
                "{name}: a drift from x/H 0 against {lo}"
            );
        }
        for f in &c.further_roofs {
            let mut flat = good.clone();
            for p in flat.further_roofs.iter_mut().filter(|p| p.roof == f.roof) {
                p.s_over_sd = (0..p.x_over_h.len())
                    .map(|j| 1.0 - 0.02 * j as f64)
                    .collect();
            }
            let id = format!("1.{}", f.roof);
            let want = match f.judgement {
                Judgement::Required => Status::Fail,
                Judgement::Report => Status::Info,
            };
            assert_eq!(status(&c, &flat, &id), want, "{name}: criterion {id}");
            let mut missing = good.clone();
            missing.further_roofs.retain(|p| p.roof != f.roof);
            assert_eq!(
                status(&c, &missing, &id),
                want,
                "{name}: {id} without its profile"
            );
        }
        println!("{name}: fails on its own defect: {failed:?}");
        // The quick scene (0.02 s, for CI) only reports the drift; every paper case judges it.
        if !name.starts_with("quick") {
            assert!(
                failed.contains(&"1"),
                "{name}: the drift's shape must be judged"
            );
        }
    }
}

/// Each criteria file stands beside its scene, the scene validates, and the two agree on the
/// paper's case: the cases of Table 3 and Table 4 (issue 26) with the published numbers.
#[test]
fn every_paper_scene_validates_and_matches_its_table_row() {
    use snowdrift::scene::Scene;
    for f in criteria_files() {
        let scene_path = PathBuf::from(f.to_string_lossy().replace(".criteria.toml", ".toml"));
        let s = Scene::load(&scene_path)
            .unwrap_or_else(|e| panic!("{}: {e}", scene_path.display()))
            .scene;
        let name = scene_path
            .file_name()
            .unwrap()
            .to_string_lossy()
            .to_string();
        let c = Criteria::load(&f).unwrap();
        c.check_roofs(&f, s.geometry.snow_surfaces().len())
            .unwrap_or_else(|e| panic!("{e}"));
        // (h0 [m], v_b [m/s], input mode, n_t per 0.011 m slab [1/s], n_C) of Tables 3 and 4.
        let row = match name.trim_end_matches(".toml").trim_end_matches("-cg2") {
            "zhao2016-case2" => (0.05, 15.0, 2, 10_000.0, Some(75_658)),
            "zhao2016-case3" => (0.0, 24.0, 3, 5_000.0, Some(68_543)),
            "zhao2016-case4" => (0.0, 12.0, 3, 500.0, Some(43_353)),
            "zhao2016-table4-h075" => (0.075, 24.0, 1, 0.0, None),
            "zhao2016-table4-h050" => (0.05, 24.0, 1, 0.0, None),
            "tsuchiya2002" | "tsuchiya2002-seed2" => (0.1, 24.0, 1, 0.0, Some(124_720)),
            _ => continue,
        };
        let per_slab = s.couple.inflow_rate_per_s * 0.011 / s.geometry.span_m;
        assert_eq!(s.settle.initial_depth_m, row.0, "{name}");
        assert_eq!(s.inlet.reference_speed_m_s, row.1, "{name}");
        assert_eq!(s.couple.input_mode, row.2, "{name}");
        assert!(
            (per_slab - row.3).abs() < 0.5,
            "{name}: {per_slab} per 11 mm slab"
        );
        assert_eq!(c.particles_on_roof.expected, row.4, "{name}");
        // Counted per Table 3's 0.011 m slab (None: the scene's own span, Case 1's 0.011 m).
        let count_span = c.particles_on_roof.span_m.unwrap_or(s.geometry.span_m);
        assert_eq!(count_span, 0.011, "{name}");
        println!(
            "{name}: h0 {} m, v_b {} m/s, mode {}, n_t {per_slab:.0} /s per 11 mm",
            row.0, row.1, row.2
        );
    }
}
