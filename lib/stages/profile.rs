//! The depth-profile stage (`snowdrift-profile`): snapshots or checkpoints of a run -> the depth
//! profile of the lower roof (Sect. 4.4, Fig. 9), its evolution (Fig. 8) and, when the files hold
//! the air, u/U0 with and without snow (Fig. 13).
//!
//! Inputs: one file (`snap-<step>.h5`, `ckpt-<step>.h5` or a settled `bed.h5`) or a run
//! directory, of which all `snap-*.h5` are taken in step order, else all `ckpt-*.h5`. Every file
//! must be of the scene given (same scene hash). Outputs, in `out/`: profile.csv, profile.h5,
//! profile.svg/png, evolution.svg/png, stable.svg/png, metrics.json, and with the air
//! u-snow.svg/png, u-nosnow.svg/png, fluid.json. All are written into a staging folder inside
//! `out/` and renamed into place once every one of them is complete.

use crate::checkpoint::{
    write_attr_f64, write_attr_str, write_attr_u64, write_f64, write_u64, CheckpointReader,
    CheckpointWriter, Clock, Provenance, Stage,
};
use crate::cli::StageError;
use crate::mesh::Grid;
use crate::profile::codes::{Asce7Edition, Asce7Input, En1991Input};
use crate::profile::pipeline::SolidFractionSource;
use crate::profile::pipeline::{analyse, write_outputs, ProfileConfig, ProfileRun};
use crate::profile::recirculation::{probe_line, recirculation};
use crate::profile::trend::TREND_WINDOWS;
use crate::profile::{last_window_means, resting_mask, ParticleView, RestRule, RoofStrip};
use crate::report::{self, FieldMap, LineChart, Series, SeriesKind};
use crate::scene::{LoadedScene, Scene};
use crate::validation::criteria::Criteria;
use std::path::{Path, PathBuf};

/// Stages whose files carry particles on the roof.
pub const INPUT_STAGES: [Stage; 3] = [Stage::Settle, Stage::Couple, Stage::Snapshot];

/// Ground snow load used for the code shapes, kN/m^2. The paper gives none; the shapes are
/// plotted as load ratios, which depend on it only weakly (ASCE 7 through gamma and h_d).
pub const CODE_GROUND_LOAD_KN_M2: f64 = 1.0;

/// What `snowdrift-profile` was asked to do.
#[derive(Clone, Debug)]
pub struct ProfileOptions {
    pub scene: PathBuf,
    pub input: PathBuf,
    pub output: PathBuf,
    pub flow0: Option<PathBuf>,
    /// The validation's criteria file: its stable-state rule (tolerance, window, measure)
    /// replaces the default 5 % over 0.2 s by window means in metrics.json and the figures.
    pub criteria: Option<PathBuf>,
    pub quiet: bool,
    pub dry_run: bool,
}

fn bad(path: &Path, what: impl std::fmt::Display) -> StageError {
    StageError::bad_input(format!("{}: {what}", path.display()))
}

fn write_failed(path: &Path, what: impl std::fmt::Display) -> StageError {
    StageError {
        code: 1,
        message: format!("{}: {what}", path.display()),
    }
}

/// The files to analyse, in time order: the file itself, or a directory's snapshots (else its
/// restart checkpoints).
pub fn input_files(input: &Path) -> Result<Vec<PathBuf>, StageError> {
    if input.is_file() {
        return Ok(vec![input.to_path_buf()]);
    }
    if !input.is_dir() {
        return Err(bad(input, "no such file or directory"));
    }
    for prefix in ["snap", "ckpt"] {
        let v = crate::checkpoint::numbered(input, prefix);
        if !v.is_empty() {
            return Ok(v.into_iter().map(|(_, p)| p).collect());
        }
    }
    Err(bad(
        input,
        "run directory holds no snap-<step>.h5 and no ckpt-<step>.h5",
    ))
}

/// The scene's lower roof, `[profile]` keys and input mode mapped onto the profile pipeline.
///
/// h0 is `settle.initial_depth_m` for input modes 1 and 2 and phi is then taken from the first
/// snapshot so that its s equals h0 (docs/design.md §3). Mode 3 has no initial bed: h0 = 0, phi is the
/// solid fraction Table 3's n0 implies for a settled bed (calibration::table3), and S_d is set by
/// [`run`] to the mean final depth over the roof (our choice; the paper does not say what S_d is
/// for cases 3 and 4).
pub fn config_from_scene(scene: &Scene) -> ProfileConfig {
    let g = &scene.geometry;
    let h = g.lower_roof_height_m;
    let step = g.higher_roof_height_m - g.lower_roof_height_m;
    let mut cfg = ProfileConfig::zhao2016_case1();
    cfg.strip = RoofStrip {
        x0_m: g.lower_roof_x_m,
        length_m: g.lower_roof_length_m,
        z_roof_m: h,
        span_m: g.span_m,
        h_m: h,
    };
    cfg.bin_width_m = scene.profile.bin_width_m;
    cfg.rest = RestRule {
        max_speed_m_per_s: scene.profile.resting_speed_m_s,
        ..RestRule::default()
    };
    let h0 = scene.settle.initial_depth_m;
    if scene.couple.input_mode == 3 {
        cfg.h0_m = 0.0;
        cfg.s_d_m = None;
        cfg.solid_fraction = SolidFractionSource::Given {
            value: table3_solid_fraction(),
        };
    } else {
        cfg.h0_m = h0;
        cfg.s_d_m = None;
        cfg.solid_fraction = SolidFractionSource::FromInitialDepth;
    }
    if step > 0.0 {
        cfg.asce7 = Some(Asce7Input {
            edition: Asce7Edition::Asce7_16,
            pg_kn_m2: CODE_GROUND_LOAD_KN_M2,
            lower_roof_m: g.lower_roof_length_m,
            upper_roof_m: g.higher_roof_length_m,
            step_m: step,
            ce: 1.0,
            ct: 1.0,
            is: 1.0,
        });
        cfg.en1991 = Some(En1991Input {
            sk_kn_m2: CODE_GROUND_LOAD_KN_M2,
            b1_m: g.higher_roof_length_m,
            b2_m: g.lower_roof_length_m,
            h_m: step,
            upper_slope_deg: 0.0,
            mu_s_sliding: 0.0,
            ce: 1.0,
            ct: 1.0,
        });
    } else {
        cfg.asce7 = None;
        cfg.en1991 = None;
    }
    cfg
}

/// Solid fraction of Table 3 case 1's bed (n0 V_p / (L W h0), about 0.60).
fn table3_solid_fraction() -> f64 {
    use crate::calibration::table3::{load_cases, table3_bookkeeping, BookkeepingAssumptions};
    load_cases()
        .and_then(|rows| table3_bookkeeping(&rows, &BookkeepingAssumptions::default()))
        .ok()
        .and_then(|f| f.cases.first().and_then(|c| c.implied_solid_fraction))
        .unwrap_or(0.6)
}

/// The inlet power-law speed at z = H: U0 = v_b (H / z_b)^alpha (Table 2), m/s.
pub fn inlet_u0(scene: &Scene) -> f64 {
    let i = &scene.inlet;
    i.reference_speed_m_s
        * (scene.geometry.lower_roof_height_m / i.reference_height_m).powf(i.power_law_exponent)
}

/// The particles of one file as the profile needs them.
#[derive(Clone, Debug)]
pub struct SnapshotData {
    pub path: PathBuf,
    pub stage: Stage,
    pub time_s: f64,
    pub step: u64,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    pub radius: Vec<f64>,
    pub speed: Vec<f64>,
    pub has_fluid: bool,
}

impl SnapshotData {
    pub fn view(&self) -> ParticleView<'_> {
        ParticleView {
            x: &self.x,
            z: &self.z,
            radius: &self.radius,
            y: Some(&self.y),
            speed: Some(&self.speed),
        }
    }
}

/// Open `path`, check its stage and scene, read its particles (only /particles: id, radius,
/// position, velocity as `save_dem` writes them, so a snapshot need not carry the contact
/// history) and its clock (/clock, else the /dem attributes).
pub fn read_snapshot(path: &Path, scene: &LoadedScene) -> Result<SnapshotData, StageError> {
    use crate::checkpoint::{read_attr_f64, read_attr_u64, read_f64, read_u64, read_v3};
    let r = CheckpointReader::open(path, &INPUT_STAGES)?;
    r.require_keys(scene, r.stage.scope())?;
    let g = r.group("particles")?;
    let item = |name: &str| format!("/particles/{name}");
    let id = read_u64(&g, "id").map_err(|e| r.missing(&item("id"), e))?;
    let radius = read_f64(&g, "radius").map_err(|e| r.missing(&item("radius"), e))?;
    let pos = read_v3(&g, "position").map_err(|e| r.missing(&item("position"), e))?;
    let vel = read_v3(&g, "velocity").map_err(|e| r.missing(&item("velocity"), e))?;
    let n = id.len();
    for (name, len) in [
        ("radius", radius.len()),
        ("position", pos.len()),
        ("velocity", vel.len()),
    ] {
        if len != n {
            return Err(bad(
                path,
                format!("/particles/{name} has {len} rows, /particles/id has {n}"),
            ));
        }
    }
    let (time_s, step) = if r.has_group("clock") {
        let c: Clock = r.restore()?;
        (c.time_s, c.step)
    } else {
        let m = r.group("dem")?;
        (
            read_attr_f64(&m, "time_s").map_err(|e| r.missing("/dem time_s", e))?,
            read_attr_u64(&m, "step").map_err(|e| r.missing("/dem step", e))?,
        )
    };
    let mut out = SnapshotData {
        path: path.to_path_buf(),
        stage: r.stage,
        time_s,
        step,
        x: Vec::with_capacity(n),
        y: Vec::with_capacity(n),
        z: Vec::with_capacity(n),
        radius,
        speed: Vec::with_capacity(n),
        has_fluid: r.has_group("fluid"),
    };
    for i in 0..n {
        let [x, y, z] = pos[i];
        let [u, v, w] = vel[i];
        out.x.push(x);
        out.y.push(y);
        out.z.push(z);
        out.speed.push((u * u + v * v + w * w).sqrt());
    }
    if let Some(i) = (0..n).find(|&i| {
        !(out.x[i].is_finite()
            && out.z[i].is_finite()
            && out.speed[i].is_finite()
            && out.radius[i] > 0.0)
    }) {
        return Err(bad(
            path,
            format!(
                "/particles row {i} (id {}): position ({}, {}), speed {} m/s, radius {} m \
                 (need finite values and radius > 0)",
                id[i], out.x[i], out.z[i], out.speed[i], out.radius[i]
            ),
        ));
    }
    Ok(out)
}

fn describe_strip(s: &RoofStrip) -> String {
    format!(
        "lower roof x {:.3}..{:.3} m at z {:.3} m",
        s.x0_m,
        s.x0_m + s.length_m,
        s.z_roof_m
    )
}

/// A folder inside the output folder where files are completed before being renamed into it;
/// removed (with anything left in it) when dropped.
pub struct Staging {
    dir: PathBuf,
    out: PathBuf,
}

impl Staging {
    pub fn new(out: &Path, tag: &str) -> Result<Self, StageError> {
        std::fs::create_dir_all(out).map_err(|e| write_failed(out, e))?;
        let dir = out.join(format!(".{tag}-staging-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).map_err(|e| write_failed(&dir, e))?;
        Ok(Staging {
            dir,
            out: out.to_path_buf(),
        })
    }
    pub fn path(&self) -> &Path {
        &self.dir
    }
    /// Rename each staged file (a path inside the staging folder) to the same name in the
    /// output folder; returns the final paths.
    pub fn publish(self, files: &[PathBuf]) -> Result<Vec<PathBuf>, StageError> {
        let mut done = Vec::with_capacity(files.len());
        for f in files {
            let name = f
                .file_name()
                .ok_or_else(|| write_failed(f, "staged output has no file name"))?;
            let target = self.out.join(name);
            std::fs::rename(f, &target).map_err(|e| write_failed(&target, e))?;
            done.push(target);
        }
        Ok(done)
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The stage: returns the files written (empty for a dry run).
pub fn run(o: &ProfileOptions) -> Result<Vec<PathBuf>, StageError> {
    let scene = Scene::load(&o.scene)?;
    let mut cfg = config_from_scene(&scene.scene);
    if let Some(path) = &o.criteria {
        cfg.set_stable_rule(Criteria::load(path)?.stable_state.rule());
    }
    let files = input_files(&o.input)?;
    let mut snaps = Vec::with_capacity(files.len());
    for f in &files {
        snaps.push(read_snapshot(f, &scene)?);
    }
    for w in snaps.windows(2) {
        if !(w[1].time_s > w[0].time_s) {
            return Err(bad(
                &w[1].path,
                format!(
                    "simulated time {} s does not follow {} s of {} (snapshots must be in time order)",
                    w[1].time_s,
                    w[0].time_s,
                    w[0].path.display()
                ),
            ));
        }
    }
    // The bed phi is measured on (modes 1-2: the first file) must have particles on the roof.
    let resting: Vec<usize> = snaps
        .iter()
        .map(|s| {
            resting_mask(&s.view(), &cfg.strip, &cfg.rest)
                .map(|m| m.iter().filter(|&&b| b).count())
                .map_err(|e| bad(&s.path, e))
        })
        .collect::<Result<_, _>>()?;
    let first_needed = cfg.h0_m > 0.0;
    if first_needed && resting[0] == 0 || resting.iter().all(|&n| n == 0) {
        let s = if first_needed {
            &snaps[0]
        } else {
            &snaps[snaps.len() - 1]
        };
        return Err(bad(
            &s.path,
            format!(
                "no particles rest on the roof ({} particles in the file; {}; resting = slower \
                 than {} m/s and in contact with the roof)",
                s.x.len(),
                describe_strip(&cfg.strip),
                cfg.rest.max_speed_m_per_s
            ),
        ));
    }
    let fluid_pair = fluid_inputs(o, &snaps)?;
    if o.dry_run || !o.quiet {
        println!(
            "snowdrift-profile: scene '{}' ({}); {} input file(s), t = {:.4}..{:.4} s; bins of {} m \
             over x/H 0..{:.2}; h0 {} m",
            scene.scene.scene.name,
            describe_strip(&cfg.strip),
            snaps.len(),
            snaps[0].time_s,
            snaps[snaps.len() - 1].time_s,
            cfg.bin_width_m,
            cfg.strip.length_m / cfg.strip.h_m,
            cfg.h0_m
        );
        for (s, n) in snaps.iter().zip(&resting) {
            println!(
                "  {} ({}, step {}, t = {:.4} s): {} particles, {} resting on the roof{}",
                s.path.display(),
                s.stage.name(),
                s.step,
                s.time_s,
                s.x.len(),
                n,
                if s.has_fluid { ", /fluid" } else { "" }
            );
        }
        match &fluid_pair {
            Some((a, b)) => println!(
                "  u/U0 maps from {} (with snow) and {} (without), U0 = {:.4} m/s",
                a.display(),
                b.display(),
                inlet_u0(&scene.scene)
            ),
            None => println!("  no u/U0 maps (no /fluid in the inputs, or no flow0.h5)"),
        }
    }
    for (s, n) in snaps.iter().zip(&resting) {
        if *n == 0 && !o.quiet {
            eprintln!(
                "snowdrift-profile: warning: {}: no particles rest on the roof",
                s.path.display()
            );
        }
    }
    if o.dry_run {
        println!(
            "dry run: would write profile.csv, profile.h5, profile.svg/png, evolution.svg/png, \
             stable.svg/png, metrics.json{} into {}",
            if fluid_pair.is_some() {
                ", u-snow.svg/png, u-nosnow.svg/png, fluid.json"
            } else {
                ""
            },
            o.output.display()
        );
        return Ok(vec![]);
    }
    let views: Vec<(f64, ParticleView)> = snaps.iter().map(|s| (s.time_s, s.view())).collect();
    if cfg.h0_m <= 0.0 && cfg.s_d_m.is_none() {
        // Mode 3 (no initial bed): S_d = the mean final depth, so s/S_d shows the drift's shape.
        let mut probe = cfg.clone();
        probe.s_d_m = Some(1.0);
        let r = analyse(&probe, &views).map_err(|e| bad(&o.input, e))?;
        let s = &r.profiles[r.profiles.len() - 1].1.s_volume_m;
        cfg.s_d_m = Some(s.iter().sum::<f64>() / s.len() as f64);
    }
    let run = analyse(&cfg, &views).map_err(|e| bad(&o.input, e))?;
    let staging = Staging::new(&o.output, "profile")?;
    let mut staged =
        write_outputs(&run, &cfg, staging.path()).map_err(|e| write_failed(&o.output, e))?;
    staged.extend(plot_stable(&run, staging.path())?);
    staged.extend(plot_convergence(&run, staging.path())?);
    staged.push(write_profile_h5(&run, &scene, &snaps, staging.path())?);
    if let Some((with_snow, without)) = &fluid_pair {
        // The probe line over the snow follows the surface of the profile of the same file.
        let j = snaps
            .iter()
            .position(|s| &s.path == with_snow)
            .unwrap_or(snaps.len() - 1);
        let p = &run.profiles[j].1;
        let surface: Vec<(f64, f64)> = p
            .x_centres_m
            .iter()
            .copied()
            .zip(p.s_surface_m.iter().copied())
            .collect();
        staged.extend(fluid_figures(
            &scene,
            with_snow,
            without,
            &surface,
            staging.path(),
        )?);
    }
    let written = staging.publish(&staged)?;
    if !o.quiet {
        let m = &run.metrics.metrics;
        println!(
            "peak s/S_d {:.3} at x/H {:.3}; end erosion {:.4} m; phi {:.4}; stable {}",
            m.peak_s_over_sd,
            m.peak_x_over_h,
            m.end_erosion_depth_m,
            m.solid_fraction,
            match m.stable.t_stable_s {
                Some(t) => format!("from t = {t:.3} s"),
                None => "not detected".into(),
            }
        );
        for f in &written {
            println!("wrote {}", f.display());
        }
    }
    Ok(written)
}

/// (file with snow, flow0 file) when the last input holding /fluid and a flow0.h5 both exist.
fn fluid_inputs(
    o: &ProfileOptions,
    snaps: &[SnapshotData],
) -> Result<Option<(PathBuf, PathBuf)>, StageError> {
    let with_snow = snaps
        .iter()
        .rev()
        .find(|s| s.has_fluid)
        .map(|s| s.path.clone());
    let flow0 = match &o.flow0 {
        Some(p) => {
            if !p.is_file() {
                return Err(bad(p, "--flow0: no such file"));
            }
            Some(p.clone())
        }
        None => {
            let dir = if o.input.is_dir() {
                o.input.clone()
            } else {
                o.input.parent().map(Path::to_path_buf).unwrap_or_default()
            };
            let p = dir.join("flow0.h5");
            p.is_file().then_some(p)
        }
    };
    Ok(with_snow.zip(flow0))
}

/// s/s_max of the snapshots from the stable time on (at most 6, evenly spread; the last 4 when
/// no stable state was found), and dashed, the two window means the `window_mean` measure
/// compares at the end: lines that lie on each other show principle 1 of Sect. 3.5.
fn plot_stable(run: &ProfileRun, dir: &Path) -> Result<Vec<PathBuf>, StageError> {
    let m = &run.metrics.metrics;
    let n = m.evolution_times_s.len();
    let first = match m.stable.t_stable_s {
        Some(t) => m
            .evolution_times_s
            .iter()
            .position(|&x| x >= t)
            .unwrap_or(n - 1),
        None => n.saturating_sub(4),
    };
    let span = n - first;
    let picks: Vec<usize> = if span <= 6 {
        (first..n).collect()
    } else {
        let mut v: Vec<usize> = (0..6).map(|j| first + j * (span - 1) / 5).collect();
        v.dedup();
        v
    };
    let title = match m.stable.t_stable_s {
        Some(t) => format!("Stable state: s/s_max from t = {t:.2} s"),
        None => "No stable state detected: s/s_max of the last snapshots".to_string(),
    };
    let mut chart = LineChart::new(&title, "x/H", "s/s_max");
    for &j in &picks {
        chart.series.push(Series::new(
            &format!("t = {:.3} s", m.evolution_times_s[j]),
            m.x_over_h.clone(),
            m.evolution_s_over_smax[j].clone(),
            SeriesKind::Line,
        ));
    }
    let means = last_window_means(
        &m.evolution_times_s,
        &m.evolution_s_over_smax,
        m.stable.window_s,
    );
    for w in means.iter().flatten() {
        chart.series.push(Series::new(
            &format!("mean {:.2}-{:.2} s", w.from_s, w.to_s),
            m.x_over_h.clone(),
            w.s_over_smax.clone(),
            SeriesKind::Dashed,
        ));
    }
    chart.x_range = Some((
        0.0,
        run.profiles[0].1.strip.length_m / run.profiles[0].1.strip.h_m,
    ));
    chart.y_range = Some((0.0, 1.1));
    chart.legend = report::LegendCorner::LowerRight;
    let w = report::write_line_chart(&chart, &dir.join("stable"))
        .map_err(|e| write_failed(&dir.join("stable"), e))?;
    Ok(vec![w.svg, w.png])
}

/// The stable-state measures against time: the change of the window means (judged by default)
/// and the snapshot-to-snapshot change, with the tolerance.
fn plot_convergence(run: &ProfileRun, dir: &Path) -> Result<Vec<PathBuf>, StageError> {
    let st = &run.metrics.metrics.stable;
    let times = &run.metrics.metrics.evolution_times_s;
    let mut chart = LineChart::new(
        &format!(
            "Change of s/s_max: {w} s means, snapshots, trend and fluctuation",
            w = st.window_s
        ),
        "t (s)",
        "largest change of s/s_max in a bin",
    );
    let split = |v: &[(f64, f64)]| -> (Vec<f64>, Vec<f64>) { v.iter().copied().unzip() };
    let (tw, cw) = split(&st.window_mean_history);
    let (ts, cs) = split(&st.snapshot_step_history);
    chart.series.push(Series::new(
        &format!("{} s means", st.window_s),
        tw,
        cw,
        SeriesKind::Line,
    ));
    chart.series.push(Series::new(
        "snapshot to snapshot",
        ts,
        cs,
        SeriesKind::Points,
    ));
    if !st.trend_history.is_empty() {
        let t: Vec<f64> = st.trend_history.iter().map(|h| h.t_s).collect();
        let fit_s = TREND_WINDOWS as f64 * st.window_s;
        chart.series.push(Series::new(
            &format!("trend per {} s ({fit_s} s fit)", st.window_s),
            t.clone(),
            st.trend_history
                .iter()
                .map(|h| h.trend_per_window)
                .collect(),
            SeriesKind::Line,
        ));
        chart.series.push(Series::new(
            "fluctuation floor of the means",
            t,
            st.trend_history
                .iter()
                .map(|h| h.fluctuation_floor)
                .collect(),
            SeriesKind::Line,
        ));
    }
    let (t0, t1) = (
        times.first().copied().unwrap_or(0.0),
        times.last().copied().unwrap_or(1.0),
    );
    chart.series.push(Series::new(
        &format!("tolerance {}", st.tolerance),
        vec![t0, t1],
        vec![st.tolerance; 2],
        SeriesKind::Dashed,
    ));
    let top = chart
        .series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .fold(0.0, f64::max);
    chart.x_range = Some((t0, t1.max(t0 + 1e-9)));
    chart.y_range = Some((0.0, 1.1 * top));
    chart.legend = report::LegendCorner::UpperRight;
    let w = report::write_line_chart(&chart, &dir.join("convergence"))
        .map_err(|e| write_failed(&dir.join("convergence"), e))?;
    Ok(vec![w.svg, w.png])
}

/// profile.h5: the final profile and the evolution, with the scene's root attributes.
fn write_profile_h5(
    run: &ProfileRun,
    scene: &LoadedScene,
    snaps: &[SnapshotData],
    dir: &Path,
) -> Result<PathBuf, StageError> {
    let last_file = &snaps[snaps.len() - 1].path;
    let prov = Provenance::from_scene(scene).with_parent(last_file);
    let path = dir.join("profile.h5");
    let w = CheckpointWriter::create(&path, Stage::Profile, &prov)?;
    let (t, p) = &run.profiles[run.profiles.len() - 1];
    let m = &run.metrics.metrics;
    (|| -> hdf5::Result<()> {
        let g = w.root().create_group("profile")?;
        write_attr_f64(&g, "time_s", *t)?;
        write_attr_f64(&g, "s_d_m", run.s_d_m)?;
        write_attr_f64(&g, "h0_m", m.h0_m)?;
        write_attr_f64(&g, "solid_fraction", m.solid_fraction)?;
        write_attr_f64(&g, "bin_width_m", p.bin_width_m)?;
        write_attr_f64(&g, "h_m", p.strip.h_m)?;
        write_attr_f64(&g, "x0_m", p.strip.x0_m)?;
        write_attr_f64(&g, "peak_s_over_sd", m.peak_s_over_sd)?;
        write_attr_f64(&g, "peak_x_over_h", m.peak_x_over_h)?;
        write_attr_u64(&g, "n_resting", p.n_resting as u64)?;
        write_f64(&g, "x_edges", &p.x_edges_m, "m")?;
        write_f64(&g, "x_centres", &p.x_centres_m, "m")?;
        write_f64(&g, "x_over_h", &p.x_over_h(), "1")?;
        write_f64(&g, "s_volume", &p.s_volume_m, "m")?;
        write_f64(&g, "s_surface", &p.s_surface_m, "m")?;
        write_f64(&g, "s_over_sd", &p.s_over_sd(run.s_d_m), "1")?;
        let counts: Vec<u64> = p.count.iter().map(|&c| c as u64).collect();
        write_u64(&g, "count", &counts, "1")?;
        let e = w.root().create_group("evolution")?;
        write_f64(&e, "time", &m.evolution_times_s, "s")?;
        let nb = m.x_over_h.len();
        let flat: Vec<f64> = m.evolution_s_over_smax.iter().flatten().copied().collect();
        let arr = ndarray::Array2::from_shape_vec((m.evolution_times_s.len(), nb), flat)
            .map_err(|e| hdf5::Error::from(e.to_string().as_str()))?;
        let ds = e
            .new_dataset_builder()
            .with_data(&arr)
            .create("s_over_smax")?;
        write_attr_str(&ds, "units", "1 (rows: snapshots, columns: bins)")?;
        let sources: Vec<String> = snaps.iter().map(|s| s.path.display().to_string()).collect();
        write_attr_str(&e, "sources", &sources.join("\n"))?;
        Ok(())
    })()
    .map_err(|e| w.err(e))?;
    Ok(w.commit()?)
}

/// Cell-centred u from the x-face velocities ((nx+1) nz, index i + (nx+1) k): the mean of the
/// two faces of each cell.
pub fn cell_centre_u(grid: &Grid, u_faces: &[f64]) -> Result<Vec<f64>, String> {
    let (nx, nz) = (grid.nx(), grid.nz());
    if u_faces.len() != (nx + 1) * nz {
        return Err(format!(
            "/fluid/u has {} values; the {nx} x {nz} grid needs (nx+1) nz = {}",
            u_faces.len(),
            (nx + 1) * nz
        ));
    }
    let mut u = vec![0.0; nx * nz];
    for k in 0..nz {
        for i in 0..nx {
            u[i + nx * k] = 0.5 * (u_faces[i + (nx + 1) * k] + u_faces[i + 1 + (nx + 1) * k]);
        }
    }
    Ok(u)
}

/// The grid (the file's /mesh, else the scene's) and u/U0 at cell centres of one file.
fn read_u_over_u0(
    path: &Path,
    stages: &[Stage],
    scene: &LoadedScene,
    u0: f64,
) -> Result<(Grid, Vec<f64>, f64), StageError> {
    let r = CheckpointReader::open(path, stages)?;
    r.require_keys(scene, r.stage.scope())?;
    let grid: Grid = if r.has_group("mesh") {
        r.restore()?
    } else {
        crate::mesh::build_stepped_roof(&scene.scene)
    };
    let g = r.group("fluid")?;
    let uf = crate::checkpoint::read_f64(&g, "u").map_err(|e| r.missing("/fluid/u", e))?;
    let u = cell_centre_u(&grid, &uf).map_err(|e| bad(path, e))?;
    if let Some(c) = (0..u.len()).find(|&c| !grid.solid[c] && !u[c].is_finite()) {
        return Err(bad(
            path,
            format!("/fluid/u is not finite in fluid cell {c}"),
        ));
    }
    let t = if r.has_group("clock") {
        r.restore::<Clock>()?.time_s
    } else {
        0.0
    };
    Ok((grid, u.iter().map(|v| v / u0).collect(), t))
}

/// Fig. 13 window: x/H from the windward wall and z/H, clipped to the domain.
fn fig13_view(grid: &Grid, x0: f64, h: f64) -> ((f64, f64), (f64, f64)) {
    let xlo = ((grid.xf[0] - x0) / h).max(-1.0);
    let xhi = ((grid.xf[grid.nx()] - x0) / h).min(8.0);
    let zhi = (grid.zf[grid.nz()] / h).min(3.0);
    ((xlo, xhi), ((grid.zf[0] / h).max(0.0), zhi))
}

/// Min and max of u/U0 over fluid cells whose centre lies in the window (scaled coordinates).
fn range_in(grid: &Grid, v: &[f64], x0: f64, h: f64, win: ((f64, f64), (f64, f64))) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..grid.nz() {
        for i in 0..grid.nx() {
            let c = i + grid.nx() * k;
            let (xs, zs) = ((grid.xc(i) - x0) / h, grid.zc(k) / h);
            if !grid.solid[c]
                && xs >= win.0 .0
                && xs <= win.0 .1
                && zs >= win.1 .0
                && zs <= win.1 .1
            {
                lo = lo.min(v[c]);
                hi = hi.max(v[c]);
            }
        }
    }
    (lo, hi)
}

/// Linear interpolation in (x, y) samples sorted by x, held constant beyond the ends.
fn interpolate(samples: &[(f64, f64)], x: f64) -> f64 {
    match samples.iter().position(|&(xs, _)| xs >= x) {
        None => samples.last().map_or(0.0, |s| s.1),
        Some(0) => samples[0].1,
        Some(j) => {
            let ((x0, y0), (x1, y1)) = (samples[j - 1], samples[j]);
            y0 + (y1 - y0) * (x - x0) / (x1 - x0)
        }
    }
}

/// Height of the probe line above the surface, in H (issue 4: u/U0 at 0.05 H above the roof).
pub const PROBE_HEIGHT_H: f64 = 0.05;

/// u/U0 maps with and without snow on one colour scale; fluid.json with the strength of the
/// reversed flow over the lower roof below the step top (x/H 0-3, z/H 1-2) and the leading-edge
/// bubble and step vortex on a probe line PROBE_HEIGHT_H above the surface (the bare roof, or the
/// snow surface `surface` = (x, s_top) of the same file); probe-lines.csv with both lines.
/// Sect. 4.7: the step vortex should be no stronger with snow.
fn fluid_figures(
    scene: &LoadedScene,
    with_snow: &Path,
    without: &Path,
    surface: &[(f64, f64)],
    dir: &Path,
) -> Result<Vec<PathBuf>, StageError> {
    let s = &scene.scene;
    let u0 = inlet_u0(s);
    let (h, x0) = (s.geometry.lower_roof_height_m, s.geometry.lower_roof_x_m);
    let (g1, v1, t1) = read_u_over_u0(with_snow, &[Stage::Couple, Stage::Snapshot], scene, u0)?;
    let (g0, v0, _) = read_u_over_u0(without, &[Stage::Flow], scene, u0)?;
    if g0.nx() != g1.nx() || g0.nz() != g1.nz() {
        return Err(bad(
            without,
            format!(
                "grid {} x {} differs from the {} x {} of {}",
                g0.nx(),
                g0.nz(),
                g1.nx(),
                g1.nz(),
                with_snow.display()
            ),
        ));
    }
    let view = fig13_view(&g1, x0, h);
    let (a0, b0) = range_in(&g0, &v0, x0, h, view);
    let (a1, b1) = range_in(&g1, &v1, x0, h, view);
    let range = (a0.min(a1), b0.max(b1));
    let range = if range.0.is_finite() && range.1 > range.0 {
        range
    } else {
        (-0.5, 1.5)
    };
    let mut out = Vec::new();
    for (grid, vals, stem, title) in [
        (
            &g1,
            &v1,
            "u-snow",
            format!("u/U0 with snow (t = {t1:.3} s)"),
        ),
        (
            &g0,
            &v0,
            "u-nosnow",
            "u/U0 without snow (flow0)".to_string(),
        ),
    ] {
        let mut map = FieldMap::from_grid(grid, vals);
        map.title = title;
        map.x_label = "x/H (from the windward wall)".into();
        map.y_label = "z/H".into();
        map.bar_label = "u/U0".into();
        map.length_scale_m = h;
        map.origin_m = (x0, 0.0);
        map.view = Some(view);
        map.range = Some(range);
        map.levels = 16;
        if stem == "u-snow" {
            // The snow surface of the same file, on the lower roof.
            let roof_z = s.geometry.lower_roof_height_m;
            map.surface = Some(surface.iter().map(|&(x, d)| (x, roof_z + d)).collect());
        }
        let w = report::write_field_map(&map, &dir.join(stem))
            .map_err(|e| write_failed(&dir.join(stem), e))?;
        out.extend([w.svg, w.png]);
    }
    let step_box = (
        (0.0, s.geometry.lower_roof_length_m / h),
        (1.0, s.geometry.higher_roof_height_m / h),
    );
    let (min1, _) = range_in(&g1, &v1, x0, h, step_box);
    let (min0, _) = range_in(&g0, &v0, x0, h, step_box);
    let roof = (x0, x0 + s.geometry.lower_roof_length_m);
    let dz = PROBE_HEIGHT_H * h;
    let line1 = probe_line(&g1, &v1, roof, h, dz, &|x| interpolate(surface, x))
        .map_err(|e| bad(with_snow, e))?;
    let line0 = probe_line(&g0, &v0, roof, h, dz, &|_| 0.0).map_err(|e| bad(without, e))?;
    let length_h = s.geometry.lower_roof_length_m / h;
    let rec1 = recirculation(&line1, length_h, PROBE_HEIGHT_H);
    let rec0 = recirculation(&line0, length_h, PROBE_HEIGHT_H);
    let csv = dir.join("probe-lines.csv");
    let text = report::csv_text(
        &[format!(
            "u/U0 on a line {PROBE_HEIGHT_H} H above the surface (bare roof / snow surface), U0 = {u0:.6} m/s"
        )],
        &["x_over_h", "z_nosnow_m", "u_over_u0_nosnow", "z_snow_m", "u_over_u0_snow"],
        (0..line0.x_over_h.len().min(line1.x_over_h.len())).map(|j| {
            [
                line0.x_over_h[j],
                line0.z_m[j],
                line0.u_over_u0[j],
                line1.z_m[j],
                line1.u_over_u0[j],
            ]
            .map(|v| format!("{v:.6}"))
            .to_vec()
        }),
    );
    std::fs::write(&csv, text).map_err(|e| write_failed(&csv, e))?;
    out.push(csv);
    let json = serde_json::json!({
        "u0_m_s": u0,
        "u0_definition": "v_b (H/z_b)^alpha, the inlet power law at z = H",
        "with_snow_file": with_snow.display().to_string(),
        "with_snow_time_s": t1,
        "without_snow_file": without.display().to_string(),
        "window_x_over_h": [view.0 .0, view.0 .1],
        "window_z_over_h": [view.1 .0, view.1 .1],
        "colour_range_u_over_u0": [range.0, range.1],
        "step_box_x_over_h": [step_box.0 .0, step_box.0 .1],
        "step_box_z_over_h": [step_box.1 .0, step_box.1 .1],
        "min_u_over_u0_step_box_with_snow": finite_or_null(min1),
        "min_u_over_u0_step_box_without_snow": finite_or_null(min0),
        "recirculation_with_snow": rec1,
        "recirculation_without_snow": rec0,
    });
    let p = dir.join("fluid.json");
    let text = serde_json::to_string_pretty(&json).map_err(|e| write_failed(&p, e))?;
    std::fs::write(&p, text).map_err(|e| write_failed(&p, e))?;
    out.push(p);
    Ok(out)
}

fn finite_or_null(v: f64) -> serde_json::Value {
    if v.is_finite() {
        serde_json::json!(v)
    } else {
        serde_json::Value::Null
    }
}
