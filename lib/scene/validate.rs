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
    fn range(
        &self,
        key: &str,
        v: f64,
        ok: bool,
        allowed: impl Into<String>,
    ) -> Result<(), SceneError> {
        if let Some(r) = &self.record {
            r.borrow_mut().push((key.into(), allowed.into()));
            return Ok(());
        }
        if ok && v.is_finite() {
            Ok(())
        } else {
            Err(SceneError::Range {
                file: self.file.to_path_buf(),
                key: key.into(),
                value: format!("{v}"),
                allowed: allowed.into(),
            })
        }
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
    c.positive("geometry.domain_length_m", g.domain_length_m, "m")?;
    c.positive("geometry.domain_height_m", g.domain_height_m, "m")?;
    c.positive(
        "geometry.lower_roof_x_m",
        g.lower_roof_x_m,
        "m (the windward wall must lie inside the domain)",
    )?;
    c.positive("geometry.lower_roof_height_m", g.lower_roof_height_m, "m")?;
    c.positive("geometry.lower_roof_length_m", g.lower_roof_length_m, "m")?;
    c.range(
        "geometry.higher_roof_height_m",
        g.higher_roof_height_m,
        g.higher_roof_height_m > g.lower_roof_height_m && g.higher_roof_height_m < g.domain_height_m,
        format!(
            "must exceed geometry.lower_roof_height_m ({}) and stay below geometry.domain_height_m ({}) m",
            g.lower_roof_height_m, g.domain_height_m
        ),
    )?;
    c.positive("geometry.higher_roof_length_m", g.higher_roof_length_m, "m")?;
    let building_end = g.lower_roof_x_m + g.lower_roof_length_m + g.higher_roof_length_m;
    c.range(
        "geometry.domain_length_m",
        g.domain_length_m,
        g.domain_length_m > building_end,
        format!("must exceed the building's downwind end at x = {building_end} m"),
    )?;
    // The blocks the mesh and the walls are built from (lib/scene/building.rs): for the stepped
    // keys block 0 is the lower roof and block 1 the higher roof.
    if c.record.is_none() {
        if let Err(e) = g
            .building()
            .check(g.domain_length_m, g.domain_height_m, s.mesh.min_cell_m)
        {
            let key = match e.index {
                0 => "geometry.lower_roof_length_m",
                _ => "geometry.higher_roof_length_m",
            };
            let value = match e.index {
                0 => g.lower_roof_length_m,
                _ => g.higher_roof_length_m,
            };
            return Err(SceneError::Range {
                file: c.file.to_path_buf(),
                key: key.into(),
                value: format!("{value}"),
                allowed: format!(
                    "{e} (block 0 is the lower roof, block 1 the higher roof of the stepped keys)"
                ),
            });
        }
    }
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
        m.min_cell_m <= g.lower_roof_height_m / 4.0,
        "must be at most a quarter of the lower roof height",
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

    let st = &s.settle;
    let step = g.higher_roof_height_m - g.lower_roof_height_m;
    c.range(
        "settle.initial_depth_m",
        st.initial_depth_m,
        st.initial_depth_m >= 0.0 && st.initial_depth_m < step,
        format!("must lie in [0, {step}) m: the bed must stay below the higher roof"),
    )?;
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
    {
        // With inflow (input modes 2 and 3) the insertion box (coupling::inflow::insertion_box)
        // must lie inside the domain and hold the largest parcel in z.
        let no_inflow = cp.input_mode == 1;
        let h = g.lower_roof_height_m;
        let ([x_lo, _, _], [_, _, z_hi]) =
            crate::coupling::inflow::insertion_box(g.lower_roof_x_m, h, g.span_m);
        c.range(
            "geometry.lower_roof_x_m",
            g.lower_roof_x_m,
            no_inflow || x_lo >= 0.0,
            format!(
                "must be at least 0.25 geometry.lower_roof_height_m ({:.4} m) in input modes 2 and 3: \
                 the inflow's insertion box lies upwind of the windward wall from x0 - 0.25 H",
                0.25 * h
            ),
        )?;
        c.range(
            "geometry.domain_height_m",
            g.domain_height_m,
            no_inflow || z_hi <= g.domain_height_m,
            format!(
                "must be at least 1.3 geometry.lower_roof_height_m ({z_hi:.4} m) in input modes 2 \
                 and 3: the top of the inflow's insertion box"
            ),
        )?;
        c.range(
            "geometry.lower_roof_height_m",
            h,
            no_inflow || 0.2 * h >= d_max,
            format!(
                "must be at least 5 times the largest parcel ({d_max} m) in input modes 2 and 3: \
                 the inflow's insertion box is 0.2 H tall"
            ),
        )?;
    }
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
        pr.bin_width_m > 0.0 && pr.bin_width_m <= g.lower_roof_length_m,
        "must lie in (0, geometry.lower_roof_length_m] m",
    )?;
    c.positive("profile.resting_speed_m_s", pr.resting_speed_m_s, "m/s")?;
    Ok(())
}
