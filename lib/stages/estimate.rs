//! How long a chain will take, said before it starts (`snowdrift-validate estimate`, printed by
//! `make validate`): the work of each stage from the scene (grains, cells, DEM and CFD steps
//! to the criteria's cap) times the cost per unit of work measured on a run of this project
//! (`data/cost-model.toml`, which names the run). It is a rate of the machine it was measured
//! on: expect it within a factor of two on a machine like it, and a different one elsewhere.

use super::dem_setup;
use super::settle::particles_filled;
use crate::cli::StageError;
use crate::scene::LoadedScene;
use serde::Deserialize;

/// The measured costs per unit of work, all wall seconds on 2 threads.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CostModel {
    pub source: String,
    /// Settle: per particle-step, and the simulated time a bed of 0.1 m takes to come to rest
    /// at the default 1e-12 J per grain, less this much per decade the scene's threshold lies
    /// above the default (the difference scaled with the square root of the depth, as a fall).
    pub settle_s_per_particle_step: f64,
    pub settle_simulated_s_at_0_1_m: f64,
    pub settle_simulated_s_per_ke_decade: f64,
    /// The same two for real grains (coarse_grain_factor 1).
    pub settle_s_per_particle_step_full_resolution: f64,
    pub settle_simulated_s_at_0_1_m_full_resolution: f64,
    /// The steady no-snow air, per fluid cell, and the air stage's four models side by side
    /// in units of that one solve.
    pub air_steady_s_per_fluid_cell: f64,
    pub air_models_per_steady_solve: f64,
    /// The coupled run: DEM per particle-step (saltation included) of coarse-grained parcels and
    /// of real grains (a rebuild's share differs: the parcels' skins cannot widen as far within
    /// the slab), air per fluid-cell CFD step, and coupling plus I/O as a share of those two.
    pub couple_dem_s_per_particle_step: f64,
    pub couple_dem_s_per_particle_step_full_resolution: f64,
    pub couple_air_s_per_cell_step: f64,
    pub couple_overhead_share: f64,
}

impl CostModel {
    /// The model shipped with the binary.
    pub fn builtin() -> Self {
        toml::from_str(include_str!("../../data/cost-model.toml"))
            .expect("data/cost-model.toml is valid")
    }
}

/// The simulated time a bed of `depth_m` takes to settle below `ke_threshold_j` per grain
/// (per real grain: the stage scales the threshold with a parcel's grains). The creep's decay
/// was measured from 1e-10 J to 1e-12 J; above 1e-10 J the bed is still falling and compacting,
/// so the threshold's gain stops there, and below 1e-12 J the model is not extrapolated.
pub fn settle_simulated_s(
    m: &CostModel,
    depth_m: f64,
    ke_threshold_j: f64,
    full_resolution: bool,
) -> f64 {
    let at_default = if full_resolution {
        m.settle_simulated_s_at_0_1_m_full_resolution
    } else {
        m.settle_simulated_s_at_0_1_m
    };
    let decades = (ke_threshold_j / 1e-12).log10().clamp(0.0, 2.0);
    (at_default - decades * m.settle_simulated_s_per_ke_decade) * (depth_m / 0.1).sqrt()
}

/// One stage's estimate.
#[derive(Clone, Debug)]
pub struct StageEstimate {
    pub stage: &'static str,
    /// What the stage works on, in words.
    pub work: String,
    pub wall_s: f64,
}

/// The chain's stages for `ls`, the coupled run to `until_s`.
pub fn estimate(
    ls: &LoadedScene,
    until_s: f64,
    m: &CostModel,
) -> Result<Vec<StageEstimate>, StageError> {
    let s = &ls.scene;
    let grid = crate::mesh::build_stepped_roof(s);
    let fluid = grid.solid.iter().filter(|c| !**c).count() as f64;
    let table = dem_setup::material_table(s)?;
    let dt = dem_setup::time_step(ls, &table, None, true)?;
    let n = particles_filled(ls) as f64;
    let depth = s.settle.initial_depth_m.max(0.0);
    let full = s.dem.coarse_grain_factor <= 1.0;
    let settle_steps = if n > 0.0 {
        settle_simulated_s(m, depth, s.settle.ke_threshold_j, full) / dt.dt_s
    } else {
        0.0
    };
    let settle_s_per_particle_step = if full {
        m.settle_s_per_particle_step_full_resolution
    } else {
        m.settle_s_per_particle_step
    };
    let dem_steps = until_s / dt.dt_s;
    let cfd_steps = dem_steps / s.couple.dem_steps_per_cfd_step.max(1) as f64;
    let dem_s_per_particle_step = if s.dem.coarse_grain_factor > 1.0 {
        m.couple_dem_s_per_particle_step
    } else {
        m.couple_dem_s_per_particle_step_full_resolution
    };
    // An inflow adds grains at its rate from the start: on average half of what the run
    // inserts, counted as if every grain stayed (an upper bound: at 24 m/s most leave).
    let inflow_per_s = if s.couple.input_mode >= 2 {
        dem_setup::coarse_grain(s).parcels_for(s.couple.inflow_rate_per_s)
    } else {
        0.0
    };
    let n_couple = n + 0.5 * inflow_per_s * until_s;
    let couple = (n_couple * dem_steps * dem_s_per_particle_step
        + fluid * cfd_steps * m.couple_air_s_per_cell_step)
        * (1.0 + m.couple_overhead_share);
    let grains = if inflow_per_s > 0.0 {
        format!("{n_couple:.0} grains on average (inflow {inflow_per_s:.0} /s, all kept)")
    } else {
        format!("{n:.0} grains")
    };
    Ok(vec![
        StageEstimate {
            stage: "mesh",
            work: format!("{} x {} cells", grid.nx(), grid.nz()),
            wall_s: 0.0,
        },
        StageEstimate {
            stage: "settle",
            work: format!("{n:.0} grains, about {settle_steps:.0} DEM steps"),
            wall_s: n * settle_steps * settle_s_per_particle_step,
        },
        StageEstimate {
            stage: "air",
            work: format!("{fluid:.0} fluid cells, steady"),
            wall_s: fluid * m.air_steady_s_per_fluid_cell,
        },
        StageEstimate {
            stage: "air x4",
            work: "the four turbulence options side by side (air-models.md)".into(),
            wall_s: m.air_models_per_steady_solve * fluid * m.air_steady_s_per_fluid_cell,
        },
        StageEstimate {
            stage: "couple",
            work: format!(
                "to {until_s} s: {dem_steps:.0} DEM steps of {grains}, {cfd_steps:.0} CFD steps"
            ),
            wall_s: couple,
        },
    ])
}

/// The lines `make validate` prints.
pub fn describe(rows: &[StageEstimate], m: &CostModel) -> String {
    let mut s = format!(
        "estimated time of this chain on a 2-core machine ({}; expect within a factor of 2):\n",
        m.source
    );
    for r in rows {
        s.push_str(&format!(
            "  {:<7} {:<62} {}\n",
            r.stage,
            r.work,
            if r.wall_s < 1.0 {
                "< 1 s".to_string()
            } else {
                format!("~ {}", crate::report::progress::duration(r.wall_s))
            }
        ));
    }
    let total: f64 = rows.iter().map(|r| r.wall_s).sum();
    s.push_str(&format!(
        "  whole chain ~ {} (interrupted, `make validate` resumes where it stopped)",
        crate::report::progress::duration(total)
    ));
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_is_work_times_the_measured_cost() {
        let ls = crate::scene::Scene::load(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("pipelines/tsuchiya2002-cg2.toml"),
        )
        .unwrap();
        let m = CostModel::builtin();
        let rows = estimate(&ls, 3.0, &m).unwrap();
        let couple = rows.iter().find(|r| r.stage == "couple").unwrap();
        // The model's own run: 870 wall s per simulated second on this scene (diary), so
        // 3.0 s are about 2,610 s; the work counts must reproduce it within 10 %.
        assert!(
            (couple.wall_s / 2610.0 - 1.0).abs() < 0.1,
            "{} s",
            couple.wall_s
        );
        let text = describe(&rows, &m);
        assert!(
            text.contains("whole chain ~") && text.contains("couple"),
            "{text}"
        );
        // Twice the time, twice the coupled cost.
        let r6 = estimate(&ls, 6.0, &m).unwrap();
        let c6 = r6.iter().find(|r| r.stage == "couple").unwrap().wall_s;
        assert!((c6 / couple.wall_s - 2.0).abs() < 1e-9);
    }

    #[test]
    fn an_inflow_counts_half_the_grains_it_inserts() {
        let ls = crate::scene::Scene::load(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/zhao2016-case4.toml"),
        )
        .unwrap();
        let m = CostModel::builtin();
        let rows = estimate(&ls, 100.0, &m).unwrap();
        let couple = rows.iter().find(|r| r.stage == "couple").unwrap();
        // 500 grains/s for 100 s: 25,000 on average.
        assert!(
            couple.work.contains("25000 grains on average"),
            "{}",
            couple.work
        );
        let mut bare = ls.clone();
        bare.scene.couple.input_mode = 1;
        let air_only = estimate(&bare, 100.0, &m).unwrap();
        let air_only = air_only.iter().find(|r| r.stage == "couple").unwrap();
        let dt = dem_setup::time_step(
            &ls,
            &dem_setup::material_table(&ls.scene).unwrap(),
            None,
            true,
        )
        .unwrap()
        .dt_s;
        let dem = 25_000.0
            * (100.0 / dt)
            * m.couple_dem_s_per_particle_step_full_resolution
            * (1.0 + m.couple_overhead_share);
        assert!(
            ((couple.wall_s - air_only.wall_s) / dem - 1.0).abs() < 1e-9,
            "{} - {} vs {dem}",
            couple.wall_s,
            air_only.wall_s
        );
    }

    #[test]
    fn a_higher_settle_threshold_shortens_the_settle_by_the_measured_decay() {
        let m = CostModel::builtin();
        let base = settle_simulated_s(&m, 0.1, 1e-12, true);
        assert_eq!(base, m.settle_simulated_s_at_0_1_m_full_resolution);
        assert_eq!(
            settle_simulated_s(&m, 0.1, 1e-12, false),
            m.settle_simulated_s_at_0_1_m
        );
        let ten = settle_simulated_s(&m, 0.1, 1e-11, true);
        assert!((base - ten - m.settle_simulated_s_per_ke_decade).abs() < 1e-12);
        // Outside the measured range the time is held at its ends.
        assert_eq!(settle_simulated_s(&m, 0.1, 1e-14, true), base);
        assert_eq!(
            settle_simulated_s(&m, 0.1, 1e-8, true),
            settle_simulated_s(&m, 0.1, 1e-10, true)
        );
        // A quarter of the depth falls in half the time.
        assert!((settle_simulated_s(&m, 0.025, 1e-12, true) - 0.5 * base).abs() < 1e-12);
    }
}
