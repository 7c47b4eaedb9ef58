//! validation/report.md: the verdicts, the pictures, the flow structures and the verification
//! ladder in one page a reviewer can read top to bottom.

use super::judge::{Status, Verdict};
use super::ladder::Rung;
use crate::profile::recirculation::{Recirculation, Zone};
use std::fmt::Write;

/// What the report says about the run besides the verdicts.
#[derive(Clone, Debug, Default)]
pub struct RunFacts {
    pub scene_name: String,
    pub scene_description: String,
    pub scene_file: String,
    pub scene_hash: String,
    pub criteria_file: String,
    pub criteria_source: String,
    pub producer: String,
    pub created: String,
    pub simulated_s: f64,
    pub cfd_steps: usize,
    pub snapshots: usize,
    /// Images copied beside the report: (file name, caption).
    pub images: Vec<(String, String)>,
    /// Extra sections (e.g. the air-model comparison), already in Markdown.
    pub appendices: Vec<String>,
}

fn zone_cells(z: &Option<Zone>) -> String {
    match z {
        Some(z) => format!(
            "{:.2} - {:.2} | {:.2} | {:.3}",
            z.start_x_over_h,
            z.end_x_over_h,
            z.length_over_h(),
            z.min_u_over_u0
        ),
        None => "none | - | -".into(),
    }
}

fn escape(s: &str) -> String {
    s.replace('|', "\\|")
}

pub fn failures(v: &[Verdict]) -> Vec<&Verdict> {
    v.iter().filter(|x| x.status == Status::Fail).collect()
}

pub fn render(
    facts: &RunFacts,
    verdicts: &[Verdict],
    flow: Option<(&Recirculation, &Recirculation)>,
    ladder: &[Rung],
    ladder_problems: &[String],
) -> String {
    let mut s = String::new();
    let f = facts;
    let failed = failures(verdicts);
    let _ = writeln!(s, "# Validation report: {}\n", f.scene_name);
    let _ = writeln!(s, "{}\n", f.scene_description);
    let _ = writeln!(
        s,
        "- scene `{}` (hash `{}`)\n- criteria `{}`: {}\n- produced by {} on {}\n- run: {:.4} s \
         simulated in {} CFD steps, {} snapshots",
        f.scene_file,
        &f.scene_hash[..f.scene_hash.len().min(16)],
        f.criteria_file,
        f.criteria_source,
        f.producer,
        f.created,
        f.simulated_s,
        f.cfd_steps,
        f.snapshots
    );
    let _ = writeln!(
        s,
        "\n## Result: {}\n",
        if failed.is_empty() {
            "PASS (every required criterion holds)".to_string()
        } else {
            format!(
                "FAIL ({} of the required criteria: {})",
                failed.len(),
                failed
                    .iter()
                    .map(|v| v.id.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    );
    let _ = writeln!(s, "| # | criterion | status | measured | expected |");
    let _ = writeln!(s, "|---|---|---|---|---|");
    for v in verdicts {
        let _ = writeln!(
            s,
            "| {} | {} | **{}** | {} | {} |",
            v.id,
            escape(&v.title),
            v.status.label(),
            escape(&v.measured),
            escape(&v.expected)
        );
    }
    let _ = writeln!(
        s,
        "\n`info` = measured and shown, not judged (the criteria file says `report` for this \
         scene, or there is nothing published to compare with).\n\nThe paper's Fig. 9 points \
         (simulation, field measurement, wind tunnel, Japanese code) are not published as \
         numbers, so no figure here is compared with them: the criteria judge the shape the paper \
         describes, and the depth plot shows the ASCE 7 and EN 1991-1-3 shapes for the same roof."
    );
    if let Some((without, with)) = flow {
        let _ = writeln!(
            s,
            "\n## Reversed flow over the drift roof (Sect. 4.7)\n\nOn a line {:.2} H above the \
             surface (the bare roof, or the snow surface); x/H from the windward edge.\n",
            without.probe_height_over_h
        );
        let _ = writeln!(
            s,
            "| air | structure | x/H from - to | length / H | min u/U0 |\n|---|---|---|---|---|"
        );
        for (name, r) in [("without snow", without), ("with snow", with)] {
            let _ = writeln!(
                s,
                "| {name} | leading-edge bubble | {} |",
                zone_cells(&r.leading_edge_bubble)
            );
            let _ = writeln!(
                s,
                "| {name} | step vortex{} | {} |",
                if r.merged { " (same zone)" } else { "" },
                zone_cells(&r.step_vortex)
            );
        }
    }
    if !f.images.is_empty() {
        let _ = writeln!(s, "\n## Pictures\n");
        for (file, caption) in &f.images {
            let _ = writeln!(s, "**{caption}**\n\n![{caption}]({file})\n");
        }
    }
    for a in &f.appendices {
        let _ = writeln!(s, "\n{}", a.trim_end());
    }
    let _ = writeln!(s, "\n## Verification ladder (docs/design.md §4)\n");
    if ladder.is_empty() {
        let _ = writeln!(
            s,
            "No records: the ladder's figures are written by `make test` into out/ladder/; run it \
             before `make validate` to list them here."
        );
    } else {
        let names = ["", "DEM", "air", "coupling"];
        let _ = writeln!(
            s,
            "Figures measured by the test suite (`make test`), each against its reference with the \
             test's tolerance.\n"
        );
        let _ = writeln!(
            s,
            "| rung | quantity | measured | reference | tolerance | | source | test |\n|---|---|---|---|---|---|---|---|"
        );
        for r in ladder {
            let _ = writeln!(
                s,
                "| {} | {} | {:.6} | {} | {} | {} | {} | `{}` |",
                names.get(r.rung as usize).copied().unwrap_or("?"),
                escape(&r.quantity),
                r.measured,
                if r.comparison == "at_least" {
                    format!(">= {:.6}", r.reference)
                } else {
                    format!("{:.6}", r.reference)
                },
                if r.comparison == "at_least" {
                    "-".to_string()
                } else {
                    format!("{:.2e}", r.tolerance)
                },
                if r.pass { "pass" } else { "**FAIL**" },
                escape(&r.source),
                r.test
            );
        }
        let producers: std::collections::BTreeSet<&str> =
            ladder.iter().map(|r| r.producer.as_str()).collect();
        let _ = writeln!(
            s,
            "\nMeasured by: {}.",
            producers.into_iter().collect::<Vec<_>>().join(", ")
        );
    }
    for p in ladder_problems {
        let _ = writeln!(s, "\nUnreadable ladder record skipped: `{p}`.");
    }
    s
}
