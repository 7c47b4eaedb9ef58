//! Range and consistency checks on a parsed scene. The first violation is returned, naming the
//! key, its value and the allowed range.

use super::{names, Scene, SceneError};
use std::path::Path;

struct Checker<'a> {
    file: &'a Path,
    /// When set, every rule is written down (key, what is allowed) and passes: the scene
    /// reference is made from the rules themselves.
    record: Option<std::cell::RefCell<Vec<(String, String)>>>,
}

impl Checker<'_> {
    /// One rule on `key`: recorded for the reference, or passed when `ok`, else refused showing
    /// the value as `shown` writes it.
    fn rule(
        &self,
        key: &str,
        shown: impl FnOnce() -> String,
        ok: bool,
        allowed: impl Into<String>,
    ) -> Result<(), SceneError> {
        if let Some(r) = &self.record {
            r.borrow_mut().push((key.into(), allowed.into()));
            return Ok(());
        }
        if ok {
            return Ok(());
        }
        Err(SceneError::Range {
            file: self.file.to_path_buf(),
            key: key.into(),
            value: shown(),
            allowed: allowed.into(),
        })
    }
    fn range(
        &self,
        key: &str,
        v: f64,
        ok: bool,
        allowed: impl Into<String>,
    ) -> Result<(), SceneError> {
        self.rule(key, || format!("{v}"), ok && v.is_finite(), allowed)
    }
    /// `range` for a key holding [lo, hi] (or left out), shown as written.
    fn pair(
        &self,
        key: &str,
        v: Option<[f64; 2]>,
        ok: bool,
        allowed: impl Into<String>,
    ) -> Result<(), SceneError> {
        let finite = v.is_none_or(|p| p.iter().all(|x| x.is_finite()));
        self.pair_given(key, v, ok && finite, allowed)
    }
    /// `pair` for a rule about whether the key is given at all: its values are another rule's.
    fn pair_given(
        &self,
        key: &str,
        v: Option<[f64; 2]>,
        ok: bool,
        allowed: impl Into<String>,
    ) -> Result<(), SceneError> {
        let shown = || match v {
            Some([a, b]) => format!("[{a}, {b}]"),
            None => "left out".into(),
        };
        self.rule(key, shown, ok, allowed)
    }
    fn positive(&self, key: &str, v: f64, unit: &str) -> Result<(), SceneError> {
        self.range(key, v, v > 0.0, format!("must be > 0 {unit}"))
    }
    fn within(&self, key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), SceneError> {
        self.range(
            key,
            v,
            v >= lo && v <= hi,
            format!("must lie in [{lo}, {hi}] {unit}"),
        )
    }
    fn name(&self, key: &str, v: &str, valid: &[&str]) -> Result<(), SceneError> {
        if let Some(r) = &self.record {
            r.borrow_mut()
                .push((key.into(), format!("one of {}", valid.join(", "))));
            return Ok(());
        }
        if valid.contains(&v) {
            Ok(())
        } else {
            Err(SceneError::UnknownName {
                file: self.file.to_path_buf(),
                key: key.into(),
                value: v.into(),
                valid: valid.iter().map(|s| s.to_string()).collect(),
            })
        }
    }
}

/// Largest coarse-graining factor [-] (see `dem.coarse_grain_factor`).
pub const MAX_COARSE_GRAIN: f64 = 4.0;

pub(super) fn check(s: &Scene, file: &Path) -> Result<(), SceneError> {
    rules_of(s, &Checker { file, record: None })
}

/// Every rule `check` applies to `s`, as (key, what is allowed), in the order it applies them.
/// Rules that apply only in some cases (an input mode, a coarse-graining factor) are those of
/// `s`'s case.
pub(super) fn rules(s: &Scene) -> Vec<(String, String)> {
    let c = Checker {
        file: Path::new(""),
        record: Some(Default::default()),
    };
    let _ = rules_of(s, &c);
    c.record.map(|r| r.into_inner()).unwrap_or_default()
}

fn rules_of(s: &Scene, c: &Checker) -> Result<(), SceneError> {
    let g = &s.geometry;
    geometry_rules(s, c)?;
    c.range(
        "dem.coarse_grain_factor",
        s.dem.coarse_grain_factor,
        s.dem.coarse_grain_factor >= 1.0 && s.dem.coarse_grain_factor <= MAX_COARSE_GRAIN,
        format!(
            "must lie in [1, {MAX_COARSE_GRAIN}]: a parcel stands for l^3 >= 1 real grains, and \
             beyond l = {MAX_COARSE_GRAIN} a 3 mm grain's parcel is as large as the CFD cells"
        ),
    )?;
    // The slab must hold two of the largest simulated grains (parcels of l d), and, for the
    // DEM's minimum-image neighbour search, two neighbour cutoffs 2 r_max + skin.
    let l = s.dem.coarse_grain_factor;
    let d_max = l
        * (s.particles.diameter_mean_m + s.particles.truncation_sigma * s.particles.diameter_std_m);
    let cutoff = d_max + s.dem.skin_fraction * l * s.particles.diameter_mean_m;
    let need = (2.0 * d_max).max(2.0 * cutoff);
    c.range(
        "geometry.span_m",
        g.span_m,
        g.span_m >= need,
        if l == 1.0 {
            format!(
                "must be at least two neighbour cutoffs (largest diameter {d_max} m plus the \
                 Verlet skin), {need} m"
            )
        } else {
            format!(
                "must be at least two neighbour cutoffs of the largest parcel (dem.coarse_grain_factor \
                 {l} x the largest grain, {d_max} m, plus the Verlet skin), {need} m"
            )
        },
    )?;

    let m = &s.mesh;
    c.positive("mesh.min_cell_m", m.min_cell_m, "m")?;
    c.range(
        "mesh.growth_ratio",
        m.growth_ratio,
        m.growth_ratio > 1.0 && m.growth_ratio <= 1.2,
        "must lie in (1, 1.2]: adjacent cells may differ by at most 20 %",
    )?;
    c.range(
        "mesh.max_cell_m",
        m.max_cell_m,
        m.max_cell_m >= m.min_cell_m,
        "must be >= mesh.min_cell_m",
    )?;
    c.range(
        "mesh.roof_max_cell_m",
        m.roof_max_cell_m,
        m.roof_max_cell_m >= m.min_cell_m && m.roof_max_cell_m <= m.max_cell_m,
        "must lie between mesh.min_cell_m and mesh.max_cell_m",
    )?;
    c.range(
        "mesh.min_cell_m",
        m.min_cell_m,
        m.min_cell_m <= g.roof_height_m() / 4.0,
        "must be at most a quarter of the drift roof's height H",
    )?;

    let p = &s.particles;
    c.positive("particles.diameter_mean_m", p.diameter_mean_m, "m")?;
    c.range(
        "particles.diameter_std_m",
        p.diameter_std_m,
        p.diameter_std_m >= 0.0 && p.truncation_sigma * p.diameter_std_m < p.diameter_mean_m,
        "must be >= 0 and small enough that truncation_sigma * std < mean (no negative diameters)",
    )?;
    c.within(
        "particles.truncation_sigma",
        p.truncation_sigma,
        0.0,
        6.0,
        "standard deviations",
    )?;

    let a = &s.air;
    c.positive("air.density_kg_m3", a.density_kg_m3, "kg/m^3")?;
    c.positive("air.viscosity_pa_s", a.viscosity_pa_s, "Pa s")?;
    c.within("air.gravity_m_s2", a.gravity_m_s2, 0.0, 100.0, "m/s^2")?;
    c.name("air.turbulence", &a.turbulence, names::TURBULENCE)?;

    let i = &s.inlet;
    c.within(
        "inlet.reference_speed_m_s",
        i.reference_speed_m_s,
        0.0,
        100.0,
        "m/s",
    )?;
    c.positive("inlet.reference_height_m", i.reference_height_m, "m")?;
    c.within(
        "inlet.power_law_exponent",
        i.power_law_exponent,
        0.0,
        1.0,
        "",
    )?;

    let dm = &s.dem;
    if let Some(f) = dm.dt_fraction {
        c.range(
            "dem.dt_fraction",
            f,
            f > 0.0 && f <= 2.0,
            "must lie in (0, 2] of the Rayleigh step",
        )?;
    }
    c.name("dem.contact", &dm.contact, names::CONTACT)?;
    c.name("dem.cohesion", &dm.cohesion, names::COHESION)?;
    c.name("dem.rolling", &dm.rolling, names::ROLLING)?;
    c.name("dem.cohesion_area", &dm.cohesion_area, names::COHESION_AREA)?;
    // JKR's force grows as gamma R, not as R^2: a parcel of l grains would need gamma scaled by
    // l to keep the similarity that coarse graining rests on (`dem::coarse_grain`).
    c.range(
        "dem.coarse_grain_factor",
        s.dem.coarse_grain_factor,
        dm.cohesion != "jkr" || s.dem.coarse_grain_factor == 1.0,
        "must be 1 with dem.cohesion = \"jkr\" (JKR is not coarse-grained)",
    )?;
    c.name("dem.damping", &dm.damping, names::DAMPING)?;
    c.name(
        "dem.friction_normal_force",
        &dm.friction_normal_force,
        names::FRICTION_NORMAL_FORCE,
    )?;
    c.range(
        "dem.skin_fraction",
        dm.skin_fraction,
        dm.skin_fraction > 0.0 && dm.skin_fraction <= 1.0,
        "must lie in (0, 1] of the mean diameter",
    )?;
    c.range(
        "dem.skin_horizon_steps",
        dm.skin_horizon_steps as f64,
        dm.skin_horizon_steps <= 100_000,
        "must lie in 0..=100000 DEM steps",
    )?;
    c.range(
        "dem.partial_rebuild_share",
        dm.partial_rebuild_share,
        (0.0..=1.0).contains(&dm.partial_rebuild_share),
        "must lie in [0, 1] (0: every neighbour-list rebuild full)",
    )?;

    let st = &s.settle;
    bed_depth_rules(s, c)?;
    c.positive("settle.ke_threshold_j", st.ke_threshold_j, "J")?;
    c.positive("settle.max_time_s", st.max_time_s, "s")?;
    c.range(
        "settle.checkpoint_every_steps",
        st.checkpoint_every_steps as f64,
        st.checkpoint_every_steps >= 1,
        "must be >= 1",
    )?;

    let cp = &s.couple;
    c.positive("couple.end_time_s", cp.end_time_s, "s")?;
    c.within(
        "couple.dem_steps_per_cfd_step",
        cp.dem_steps_per_cfd_step as f64,
        1.0,
        1000.0,
        "",
    )?;
    c.positive("couple.snapshot_interval_s", cp.snapshot_interval_s, "s")?;
    c.positive(
        "couple.checkpoint_interval_s",
        cp.checkpoint_interval_s,
        "s",
    )?;
    c.range(
        "couple.keep_checkpoints",
        cp.keep_checkpoints as f64,
        cp.keep_checkpoints >= 1,
        "must be >= 1",
    )?;
    c.range(
        "couple.input_mode",
        cp.input_mode as f64,
        (1..=3).contains(&cp.input_mode),
        "must be 1, 2 or 3 (Fig. 3)",
    )?;
    c.range(
        "couple.inflow_rate_per_s",
        cp.inflow_rate_per_s,
        if cp.input_mode == 1 {
            cp.inflow_rate_per_s == 0.0
        } else {
            cp.inflow_rate_per_s > 0.0
        },
        "must be 0 in input mode 1 and > 0 in modes 2 and 3 [1/s]",
    )?;
    inflow_box_rules(s, c, d_max)?;
    c.range(
        "settle.initial_depth_m",
        st.initial_depth_m,
        if cp.input_mode == 3 {
            st.initial_depth_m == 0.0
        } else {
            st.initial_depth_m > 0.0
        },
        "must be 0 in input mode 3 (inflow only) and > 0 in modes 1 and 2",
    )?;
    c.name("couple.drag", &cp.drag, names::DRAG)?;
    c.name(
        "couple.void_fraction",
        &cp.void_fraction,
        names::VOID_FRACTION,
    )?;
    c.range(
        "couple.alpha_min",
        cp.alpha_min,
        cp.alpha_min > 0.0 && cp.alpha_min < 1.0,
        "must lie in (0, 1)",
    )?;
    c.within("couple.spinup_time_s", cp.spinup_time_s, 0.0, 10.0, "s")?;
    c.name("couple.dispersion", &cp.dispersion, names::DISPERSION)?;
    c.name(
        "couple.turbulence_modulation",
        &cp.turbulence_modulation,
        names::TURBULENCE_MODULATION,
    )?;
    c.range(
        "couple.pressure_rel_tol",
        cp.pressure_rel_tol,
        cp.pressure_rel_tol >= 1e-14 && cp.pressure_rel_tol <= 1e-2,
        "must lie in [1e-14, 1e-2]: below 1e-14 round-off stops the solve, above 1e-2 the \
         transient step no longer conserves mass",
    )?;

    let pr = &s.profile;
    c.range(
        "profile.bin_width_m",
        pr.bin_width_m,
        pr.bin_width_m > 0.0
            && g
                .snow_surfaces()
                .iter()
                .all(|r| pr.bin_width_m <= r.length_m),
        "must lie in (0, the shortest snow-covered roof's length] m: every snow roof gets a profile",
    )?;
    c.positive("profile.resting_speed_m_s", pr.resting_speed_m_s, "m/s")?;
    Ok(())
}

/// The inflow's insertion box (input modes 2 and 3) lies in the domain's free air and holds the
/// largest parcel: the default one upwind of the windward block (coupling::inflow::insertion_box)
/// or the one `couple.inflow_box_x_m` / `inflow_box_z_m` give.
fn inflow_box_rules(s: &Scene, c: &Checker, d_max: f64) -> Result<(), SceneError> {
    let (g, cp) = (&s.geometry, &s.couple);
    let no_inflow = cp.input_mode == 1;
    let given = [
        ("couple.inflow_box_x_m", cp.inflow_box_x_m),
        ("couple.inflow_box_z_m", cp.inflow_box_z_m),
    ];
    for (k, (key, v)) in given.iter().enumerate() {
        let (other, w) = given[1 - k];
        c.pair_given(
            key,
            *v,
            v.is_none() || (!no_inflow && w.is_some()),
            format!("is given only with couple.input_mode 2 or 3, and only with {other}"),
        )?;
    }
    if let (Some(x), Some(z)) = (cp.inflow_box_x_m, cp.inflow_box_z_m) {
        return given_box_rules(s, c, d_max, x, z);
    }
    let building = g.building();
    let (k, w) = building
        .blocks
        .iter()
        .enumerate()
        .find(|(_, b)| *b == building.windward_block())
        .expect("the windward block is one of the blocks");
    let (x_key, h_key) = if g.block.is_empty() {
        (
            "geometry.lower_roof_x_m".to_string(),
            "geometry.lower_roof_height_m".to_string(),
        )
    } else {
        (
            format!("geometry.block[{k}].x0_m"),
            format!("geometry.block[{k}].height_m"),
        )
    };
    let (x0, h) = (w.x0_m, w.height_m);
    let ([x_lo, _, _], [_, _, z_hi]) = crate::coupling::inflow::insertion_box(x0, h, g.span_m);
    c.range(
        &x_key,
        x0,
        no_inflow || x_lo >= 0.0,
        format!(
            "must be at least 0.25 {h_key} ({:.4} m) in input modes 2 and 3: the inflow's \
             insertion box lies upwind of the windward wall from x0 - 0.25 H",
            0.25 * h
        ),
    )?;
    c.range(
        "geometry.domain_height_m",
        g.domain_height_m,
        no_inflow || z_hi <= g.domain_height_m,
        format!(
            "must be at least 1.3 {h_key} ({z_hi:.4} m) in input modes 2 and 3: the top of \
             the inflow's insertion box"
        ),
    )?;
    c.range(
        &h_key,
        h,
        no_inflow || 0.2 * h >= d_max,
        format!(
            "must be at least 5 times the largest parcel ({d_max} m) in input modes 2 and 3: \
             the inflow's insertion box is 0.2 H tall"
        ),
    )?;
    Ok(())
}

/// A box the scene gives: ordered, inside the domain, two parcels wide along x and z, and clear of
/// every block (grains placed inside a wall would be pushed out by the contact force at once).
fn given_box_rules(
    s: &Scene,
    c: &Checker,
    d_max: f64,
    x: [f64; 2],
    z: [f64; 2],
) -> Result<(), SceneError> {
    let g = &s.geometry;
    let need = 2.0 * d_max;
    for (key, [lo, hi], (c0, c1), (limit_key, limit)) in [
        (
            "couple.inflow_box_x_m",
            x,
            ("x0", "x1"),
            ("domain_length_m", g.domain_length_m),
        ),
        (
            "couple.inflow_box_z_m",
            z,
            ("z0", "z1"),
            ("domain_height_m", g.domain_height_m),
        ),
    ] {
        c.pair(
            key,
            Some([lo, hi]),
            lo >= 0.0 && hi <= limit && hi - lo >= need,
            format!(
                "must be [{c0}, {c1}] with 0 <= {c0}, {c1} <= geometry.{limit_key} ({limit} m) and \
                 {c1} - {c0} at least two of the largest parcel ({need} m)"
            ),
        )?;
    }
    let building = g.building();
    for (k, b) in building.blocks.iter().enumerate() {
        let overlaps = x[0] < b.x1_m && b.x0_m < x[1] && z[0] < b.height_m && b.base_m < z[1];
        let block = if g.block.is_empty() {
            ["the lower roof", "the higher roof"][k.min(1)].to_string()
        } else {
            format!("geometry.block[{k}]")
        };
        c.pair(
            "couple.inflow_box_x_m",
            Some(x),
            !overlaps,
            format!(
                "with couple.inflow_box_z_m {z:?} must not reach into {block} (x {} to {} m, z {} \
                 to {} m): the box lies in free air",
                b.x0_m, b.x1_m, b.base_m, b.height_m
            ),
        )?;
    }
    Ok(())
}

/// The building: the stepped-roof keys, all five, or `[[geometry.block]]` entries; then the
/// block rules (lib/scene/building.rs), named by the key that sets the block.
fn geometry_rules(s: &Scene, c: &Checker) -> Result<(), SceneError> {
    let g = &s.geometry;
    c.positive("geometry.domain_length_m", g.domain_length_m, "m")?;
    c.positive("geometry.domain_height_m", g.domain_height_m, "m")?;
    let stepped = [
        ("geometry.lower_roof_x_m", g.lower_roof_x_m),
        ("geometry.lower_roof_height_m", g.lower_roof_height_m),
        ("geometry.lower_roof_length_m", g.lower_roof_length_m),
        ("geometry.higher_roof_height_m", g.higher_roof_height_m),
        ("geometry.higher_roof_length_m", g.higher_roof_length_m),
    ];
    let given: Vec<&str> = stepped
        .iter()
        .filter(|(_, v)| v.is_some())
        .map(|(k, _)| *k)
        .collect();
    if c.record.is_none() {
        let parse = |message: String| SceneError::Parse {
            file: c.file.to_path_buf(),
            message,
        };
        if !g.block.is_empty() && !given.is_empty() {
            return Err(parse(format!(
                "[geometry] gives both [[geometry.block]] entries and the stepped-roof keys \
                 ({}): give the building one way",
                given.join(", ")
            )));
        }
        if g.block.is_empty() && given.len() < stepped.len() {
            let missing: Vec<&str> = stepped
                .iter()
                .filter(|(_, v)| v.is_none())
                .map(|(k, _)| *k)
                .collect();
            return Err(parse(format!(
                "[geometry] has no [[geometry.block]] entries and lacks the stepped-roof keys {}: \
                 give the building as blocks or by all five keys",
                missing.join(", ")
            )));
        }
    }
    if g.block.is_empty() {
        stepped_rules(s, c)?;
    }
    if let Some(r) = &c.record {
        // The rules of Building::check, for the reference (a block scene is judged there).
        let mut r = r.borrow_mut();
        for (key, rule) in [
            ("x0_m", "must be > 0 m and below x1_m: the inlet needs air before the building"),
            (
                "x1_m",
                "must exceed x0_m by two mesh.min_cell_m and stay below \
                 geometry.domain_length_m: the mesh resolves both faces, the outlet needs air after",
            ),
            (
                "height_m",
                "must exceed base_m and stay below geometry.domain_height_m",
            ),
            (
                "base_m",
                "must be >= 0 m; blocks may touch, not overlap, and a gap between two blocks is at \
                 least one mesh.min_cell_m",
            ),
            (
                "snow",
                "at least one block has snow = true, on a top that other blocks do not cover \
                 entirely",
            ),
            (
                "snow_depth_m",
                "must be > 0 m, only with snow = true, and below what rises at the leeward end of \
                 the block's roof (a step, a parapet)",
            ),
        ] {
            r.push((format!("geometry.block.{key}"), rule.into()));
        }
        return Ok(());
    }
    let Err(e) = g
        .building()
        .check(g.domain_length_m, g.domain_height_m, s.mesh.min_cell_m)
    else {
        return Ok(());
    };
    let (key, value, note) = if g.block.is_empty() {
        // Block 0 is the lower roof and block 1 the higher roof of the stepped keys.
        let (key, value) = match e.index {
            0 => ("geometry.lower_roof_length_m", g.lower_roof_length_m),
            _ => ("geometry.higher_roof_length_m", g.higher_roof_length_m),
        };
        (
            key.to_string(),
            format!("{}", value.unwrap_or(0.0)),
            " (block 0 is the lower roof, block 1 the higher roof of the stepped keys)",
        )
    } else {
        let b = &g.block[e.index.min(g.block.len() - 1)];
        (
            format!("geometry.block[{}]", e.index),
            format!(
                "{{x0_m = {}, x1_m = {}, base_m = {}, height_m = {}, snow = {}{}}}",
                b.x0_m,
                b.x1_m,
                b.base_m,
                b.height_m,
                b.snow,
                b.snow_depth_m
                    .map_or(String::new(), |d| format!(", snow_depth_m = {d}"))
            ),
            "",
        )
    };
    Err(SceneError::Range {
        file: c.file.to_path_buf(),
        key,
        value,
        allowed: format!("{e}{note}"),
    })
}

/// The stepped roof's own rules, each on its key.
fn stepped_rules(s: &Scene, c: &Checker) -> Result<(), SceneError> {
    let g = &s.geometry;
    let v = |k: Option<f64>| k.unwrap_or(0.0);
    let (h_low, h_high) = (v(g.lower_roof_height_m), v(g.higher_roof_height_m));
    c.positive(
        "geometry.lower_roof_x_m",
        v(g.lower_roof_x_m),
        "m (the windward wall must lie inside the domain)",
    )?;
    c.positive("geometry.lower_roof_height_m", h_low, "m")?;
    c.positive(
        "geometry.lower_roof_length_m",
        v(g.lower_roof_length_m),
        "m",
    )?;
    c.range(
        "geometry.higher_roof_height_m",
        h_high,
        h_high > h_low && h_high < g.domain_height_m,
        format!(
            "must exceed geometry.lower_roof_height_m ({h_low}) and stay below \
             geometry.domain_height_m ({}) m",
            g.domain_height_m
        ),
    )?;
    c.positive(
        "geometry.higher_roof_length_m",
        v(g.higher_roof_length_m),
        "m",
    )?;
    let (_, building_end) = g.building().extent_x();
    c.range(
        "geometry.domain_length_m",
        g.domain_length_m,
        g.domain_length_m > building_end,
        format!("must exceed the building's downwind end at x = {building_end} m"),
    )
}

/// Each snow-covered roof's initial bed stays below what rises at its leeward end (the higher
/// roof, a parapet), so the settle's fill and the bed lie on that roof alone.
fn bed_depth_rules(s: &Scene, c: &Checker) -> Result<(), SceneError> {
    let g = &s.geometry;
    let st = &s.settle;
    if g.block.is_empty() {
        let step = g.higher_roof_height_m.unwrap_or(0.0) - g.lower_roof_height_m.unwrap_or(0.0);
        return c.range(
            "settle.initial_depth_m",
            st.initial_depth_m,
            st.initial_depth_m >= 0.0 && st.initial_depth_m < step,
            format!("must lie in [0, {step}) m: the bed must stay below the higher roof"),
        );
    }
    c.range(
        "settle.initial_depth_m",
        st.initial_depth_m,
        st.initial_depth_m >= 0.0,
        "must be >= 0 m",
    )?;
    for r in g.snow_surfaces() {
        let rise = match r.leeward {
            super::building::Leeward::Edge => continue,
            super::building::Leeward::Step { height_m, .. }
            | super::building::Leeward::Parapet { height_m, .. } => height_m,
        };
        let (key, depth) = match r.snow_depth_m {
            Some(d) => (format!("geometry.block[{}].snow_depth_m", r.block), d),
            None => ("settle.initial_depth_m".to_string(), st.initial_depth_m),
        };
        c.range(
            &key,
            depth,
            depth < rise,
            format!(
                "must lie below the {rise:.4} m that rises at the leeward end of geometry.block[{}]'s \
                 roof: the bed must stay on that roof",
                r.block
            ),
        )?;
    }
    Ok(())
}
