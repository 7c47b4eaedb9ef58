//! Every snow-covered roof surface gets the drift roof's analysis (issue 23): its own depth
//! profile, metrics and code shapes in `roof-<k>/` (k = 1, 2, ... after the drift roof, which
//! keeps the top-level files), and one table, roofs.csv, with a row per surface: where it is,
//! what rises at its leeward end, the peak s/S_d and where, the mean, the peak load of real
//! snow, and the code shapes' peak mu beside them.

use super::config::config_for_roof;
use super::fluid::RoofAir;
use crate::cli::StageError;
use crate::profile::load::load_real_kn_m2;
use crate::profile::pipeline::{analyse, write_outputs, ProfileConfig, ProfileRun};
use crate::profile::reach::drift_from_x_over_h;
use crate::profile::ParticleView;
use crate::report::csv_text;
use crate::scene::building::{Leeward, RoofSurface};
use crate::scene::Scene;
use crate::stages::staging::write_failed;
use std::path::{Path, PathBuf};

/// One roof's analysis.
pub struct RoofResult {
    pub surface: RoofSurface,
    pub cfg: ProfileConfig,
    pub run: ProfileRun,
}

/// The analysis of each snow-covered surface after the first (the drift roof, analysed by the
/// caller with the same stable-state rule), with mode 3's S_d set as the caller sets it.
pub fn analyse_other_roofs(
    scene: &Scene,
    drift_cfg: &ProfileConfig,
    views: &[(f64, ParticleView)],
    input: &Path,
) -> Result<Vec<RoofResult>, StageError> {
    let surfaces = scene.geometry.snow_surfaces();
    let mut out = vec![];
    for r in surfaces.into_iter().skip(1) {
        let mut cfg = config_for_roof(scene, &r);
        cfg.set_stable_rule(drift_cfg.stable_rule());
        let fail = |e| {
            StageError::bad_input(format!(
                "{}: roof of block {}: {e}",
                input.display(),
                r.block
            ))
        };
        set_mode3_sd(&mut cfg, views).map_err(fail)?;
        let run = analyse(&cfg, views).map_err(fail)?;
        out.push(RoofResult {
            surface: r,
            cfg,
            run,
        });
    }
    Ok(out)
}

/// Mode 3 (no initial bed): S_d = the mean final depth over the roof, so s/S_d shows the
/// drift's shape (our choice; the paper does not say). Nothing to do with an initial bed.
pub fn set_mode3_sd(
    cfg: &mut ProfileConfig,
    views: &[(f64, ParticleView)],
) -> Result<(), crate::profile::ProfileError> {
    if cfg.h0_m <= 0.0 && cfg.s_d_m.is_none() {
        let mut probe = cfg.clone();
        probe.s_d_m = Some(1.0);
        let p = analyse(&probe, views)?;
        let s = &p.profiles[p.profiles.len() - 1].1.s_volume_m;
        cfg.s_d_m = Some(s.iter().sum::<f64>() / s.len() as f64);
    }
    Ok(())
}

/// Each other roof's files into `dir/roof-<k>/`.
pub fn write_other_roofs(roofs: &[RoofResult], dir: &Path) -> Result<Vec<PathBuf>, StageError> {
    let mut files = vec![];
    for (k, r) in roofs.iter().enumerate() {
        let sub = dir.join(format!("roof-{}", k + 1));
        files.extend(write_outputs(&r.run, &r.cfg, &sub).map_err(|e| write_failed(&sub, e))?);
    }
    Ok(files)
}

/// Where each code's drift starts, x/H from the roof's windward edge (0 when it spans the roof;
/// nan when the code gives none for what the roof meets, or ASCE 7 requires no drift load).
fn code_drift_from(run: &ProfileRun, length_m: f64, h_m: f64) -> [f64; 2] {
    let m = &run.metrics;
    let from = |w: f64| ((length_m - w) / h_m).max(0.0);
    let asce = m
        .asce7
        .as_ref()
        .map(|d| (d.width_m, d.drift_required))
        .or(m
            .asce7_parapet
            .as_ref()
            .map(|d| (d.width_m, d.drift_required)))
        .filter(|(_, required)| *required)
        .map_or(f64::NAN, |(w, _)| from(w));
    let en = m
        .en1991
        .as_ref()
        .map(|d| d.ls_m)
        .or(m.en1991_obstruction.as_ref().map(|d| d.ls_m))
        .map_or(f64::NAN, from);
    [asce, en]
}

fn leeward_words(l: &Leeward) -> String {
    match l {
        Leeward::Edge => "edge".into(),
        Leeward::Step { height_m, .. } => format!("step {height_m:.3} m"),
        Leeward::Parapet { height_m, .. } => format!("parapet {height_m:.3} m"),
    }
}

/// roofs.csv: one row per snow-covered surface, the drift roof first.
pub fn roofs_csv(
    drift: (&RoofSurface, &ProfileConfig, &ProfileRun),
    others: &[RoofResult],
    air: Option<&[RoofAir]>,
    path: &Path,
) -> Result<PathBuf, StageError> {
    // The step vortex and the leading-edge bubble on the probe line: length x/H and strongest
    // backflow u/U0, without and with snow (nan: no air in the inputs, or no such zone).
    let zone = |k: usize, snow: bool, vortex: bool| -> [String; 2] {
        let z = air.and_then(|a| a.get(k)).and_then(|a| {
            let r = if snow { &a.with_snow } else { &a.without_snow };
            if vortex {
                r.step_vortex.clone()
            } else {
                r.leading_edge_bubble.clone()
            }
        });
        match z {
            Some(z) => [
                format!("{:.4}", z.length_over_h()),
                format!("{:.4}", z.min_u_over_u0),
            ],
            None => ["nan".into(), "nan".into()],
        }
    };
    let rows = std::iter::once(drift)
        .chain(others.iter().map(|r| (&r.surface, &r.cfg, &r.run)))
        .enumerate()
        .map(|(k, (s, cfg, run))| {
            let m = &run.metrics.metrics;
            let last = &run.profiles[run.profiles.len() - 1].1;
            let s_over_sd = last.s_over_sd(run.s_d_m);
            let mean = s_over_sd.iter().sum::<f64>() / s_over_sd.len().max(1) as f64;
            let peak_s = m.peak_s_over_sd * run.s_d_m;
            let code_peak = |name: &str| {
                run.codes
                    .iter()
                    .filter(|c| c.name.contains(name))
                    .flat_map(|c| c.mu.iter().copied())
                    .fold(f64::NAN, f64::max)
            };
            let reach = drift_from_x_over_h(&last.x_over_h(), &s_over_sd);
            let [asce_from, en_from] = code_drift_from(run, s.length_m, cfg.strip.h_m);
            let [vl0, vu0] = zone(k, false, true);
            let [vl1, vu1] = zone(k, true, true);
            let [bl0, _] = zone(k, false, false);
            let [bl1, _] = zone(k, true, false);
            vec![
                format!("{}", if k == 0 { "drift roof" } else { "" }),
                format!("{k}"),
                format!("{}", s.block),
                format!("{:.4}", s.x0_m),
                format!("{:.4}", s.x1_m),
                format!("{:.4}", s.z_m),
                leeward_words(&s.leeward),
                format!("{:.4}", s.length_m / cfg.strip.h_m),
                format!("{:.4}", cfg.h0_m),
                format!("{:.5}", run.s_d_m),
                format!("{:.4}", m.peak_s_over_sd),
                format!("{:.4}", m.peak_x_over_h),
                format!("{mean:.4}"),
                format!("{:.4}", load_real_kn_m2(peak_s, cfg.rho_snow_kg_m3)),
                format!("{:.4}", code_peak("ASCE")),
                format!("{:.4}", code_peak("EN 1991")),
                format!("{reach:.4}"),
                format!("{asce_from:.4}"),
                format!("{en_from:.4}"),
                m.stable
                    .t_stable_s
                    .map_or("not detected".into(), |t| format!("{t:.4}")),
                vl0,
                vu0,
                vl1,
                vu1,
                bl0,
                bl1,
            ]
        });
    let text = csv_text(
        &[
            "every snow-covered roof surface of the scene at the last snapshot (snowdrift-profile); \
             roof 0 is the drift roof (top-level files), roof k the folder roof-<k>/"
                .into(),
            "x/H from each roof's own windward edge with the scene's H; s_d_m = S_d; load of \
             the peak depth at the real snow density of the profile (rho_snow_kg_m3); code peaks \
             are mu = roof load / ground load (nan: no code shape for what the roof meets)"
                .into(),
            "drift_from: how far the drift reaches upwind, where s/S_d last falls to 1 upwind of \
             the peak (0: the windward edge); the codes' from L - w (ASCE 7) and L - l_s \
             (EN 1991-1-3), 0 when the drift spans the roof"
                .into(),
            "vortex / bubble: the reversed-flow zone ending at the roof's leeward end / starting \
             at its windward edge on the probe line 0.05 H above the bare roof or the snow \
             (fluid.json has every zone; nan: no air in the inputs or no such zone)"
                .into(),
        ],
        &[
            "role",
            "roof",
            "block",
            "x0_m",
            "x1_m",
            "z_m",
            "leeward",
            "length_over_h",
            "h0_m",
            "s_d_m",
            "peak_s_over_sd",
            "peak_x_over_h",
            "mean_s_over_sd",
            "peak_load_kn_m2",
            "asce7_peak_mu",
            "en1991_peak_mu",
            "drift_from_x_over_h",
            "asce7_drift_from_x_over_h",
            "en1991_drift_from_x_over_h",
            "stable_from_s",
            "vortex_length_over_h_nosnow",
            "vortex_min_u_over_u0_nosnow",
            "vortex_length_over_h_snow",
            "vortex_min_u_over_u0_snow",
            "bubble_length_over_h_nosnow",
            "bubble_length_over_h_snow",
        ],
        rows,
    );
    std::fs::write(path, text).map_err(|e| write_failed(path, e))?;
    Ok(path.to_path_buf())
}
