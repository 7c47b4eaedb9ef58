//! Building the DEM world of a scene: materials from the library, the stepped-roof walls, the
//! time step from the stability analysis. Shared by the settle and the coupled stages so that a
//! bed settled by one is exactly the world the other continues.

use crate::cli::StageError;
use crate::dem::stability::{analyse, CohesiveContact, StabilityAnalysis, StabilityParams};
use crate::dem::walls::ground_and_blocks;
use crate::dem::{
    rayleigh_time_step, BlowupLimits, CoarseGrain, CohesionArea, CohesionKind, ContactModelSpec,
    DemConfig, DemRng, DiameterDistribution, Domain, Interaction, Material, MaterialTable, World,
};
use crate::mesh::Grid;
use crate::scene::{InteractionProps, LoadedScene, MaterialLibrary, MaterialProps, Scene};
use std::path::Path;

/// Index of the particle material in the table; the wall material is 1.
pub const PARTICLE_MATERIAL: u16 = 0;
pub const WALL_MATERIAL: u16 = 1;

/// Settled snow of Table 3: n0/h0 = 1269-1271 particles per mm of depth over the 2.7 m x 11 mm
/// roof strip, i.e. a bulk solid fraction of 0.6046 (the same for all three initial beds). Used to
/// size the fill so that the settled bed reaches h0.
pub const TABLE3_SOLID_FRACTION: f64 = 0.6046;

/// Everything the stages need to know about the chosen time step.
#[derive(Clone, Debug)]
pub struct TimeStep {
    pub rayleigh_s: f64,
    pub fraction: f64,
    pub dt_s: f64,
    pub analysis: StabilityAnalysis,
    /// How the fraction was chosen, for the log.
    pub origin: String,
    /// The deepest resting overlap the contact laws imply, relative to the smallest radius.
    pub resting: RestingOverlap,
}

/// Largest resting overlap / radius a scene may imply: Hertz theory assumes a contact circle
/// small against the radius, and the tangential stiffness, the damping and the torque arms are
/// taken at the undeformed radius; at 0.3 R the contact radius is already 0.55 R.
pub const MAX_RESTING_OVERLAP_RATIO: f64 = 0.3;

/// Margin of the overlap detector above a cohesive contact's deepest excursion: the default
/// limit of a bed without cohesion, whose resting overlaps are near zero
/// (`BlowupLimits::default`).
pub const OVERLAP_MARGIN_RATIO: f64 = 0.1;

/// How far past its resting overlap delta_c a contact that snaps in from rest under linear
/// cohesion alone swings, undamped: to where the elastic energy (2/5) k_H d^2.5 equals the
/// cohesive work (1/2) k_c d^2, d = (5/4)^2 delta_c.
pub const SNAP_IN_FACTOR: f64 = 25.0 / 16.0;

/// The resting overlaps of a scene's contact laws, relative to the smallest radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RestingOverlap {
    /// The deepest grain-grain contact of the bed: cohesion plus the overburden (the stability
    /// analysis' `delta_rest_m`).
    pub grain_ratio: f64,
    /// A grain resting on a wall under cohesion and its own weight.
    pub wall_ratio: f64,
}

impl RestingOverlap {
    pub fn max_ratio(&self) -> f64 {
        self.grain_ratio.max(self.wall_ratio)
    }
    /// The overlap detector's limit: the snap-in swing of the deepest resting overlap plus the
    /// margin, never below the default.
    pub fn overlap_limit(&self) -> f64 {
        (SNAP_IN_FACTOR * self.max_ratio() + OVERLAP_MARGIN_RATIO)
            .max(BlowupLimits::default().max_overlap_ratio)
    }
}

fn material(name: &str, m: &MaterialProps) -> Material {
    Material {
        name: name.into(),
        density_kg_m3: m.density_kg_m3,
        youngs_modulus_pa: m.youngs_modulus_pa,
        poisson_ratio: m.poisson_ratio,
    }
}

fn interaction(p: &InteractionProps) -> Interaction {
    Interaction {
        restitution: p.restitution,
        static_friction: p.static_friction,
        rolling_friction: p.rolling_friction,
        cohesion_energy_density_j_m3: p.cohesion_energy_density_j_m3,
        surface_energy_j_m2: p.surface_energy_j_m2,
    }
}

/// Diameters of the simulated grains: the scene's, or its parcels' under coarse graining
/// (`[dem] coarse_grain_factor`, see `dem::coarse_grain`).
pub fn diameters(s: &Scene) -> DiameterDistribution {
    coarse_grain(s).parcel_diameters(&DiameterDistribution {
        mean_m: s.particles.diameter_mean_m,
        std_m: s.particles.diameter_std_m,
        trunc_sigmas: s.particles.truncation_sigma,
    })
}

/// The scene's coarse-graining factor (validated >= 1 by the scene rules).
pub fn coarse_grain(s: &Scene) -> CoarseGrain {
    CoarseGrain {
        factor: s.dem.coarse_grain_factor,
    }
}

/// The material table (particle = 0, wall = 1) from the scene's library.
pub fn material_table(s: &Scene) -> Result<MaterialTable, StageError> {
    let lib = MaterialLibrary::resolve(&s.materials.file, &s.folder)?;
    let (pn, wn) = (&s.materials.particle, &s.materials.wall);
    let pm = material(pn, lib.material("materials.particle", pn)?);
    let wm = material(wn, lib.material("materials.wall", wn)?);
    let pp = interaction(lib.interaction(pn, pn)?);
    let pw = interaction(lib.interaction(pn, wn)?);
    // Walls are fixed and never meet each other; the table needs a value all the same.
    MaterialTable::new(vec![pm, wm], &[(0, 0, pp), (0, 1, pw), (1, 1, pw)])
        .map_err(StageError::bad_input)
}

/// A restart continues only with the step it was written with: the bits of a run depend on it.
pub fn same_step(path: &Path, written_dt_s: f64, dt: &TimeStep) -> Result<(), StageError> {
    if written_dt_s.to_bits() == dt.dt_s.to_bits() {
        return Ok(());
    }
    Err(StageError::bad_input(format!(
        "{}: written with dt = {:.6e} s, this run would use {:.6e} s; resume with the same --dt-fraction",
        path.display(),
        written_dt_s,
        dt.dt_s
    )))
}

/// Choose the DEM step: the requested fraction of the Rayleigh step (flag, then scene), or the
/// stability analysis' safe fraction when none is given. A request above the critical fraction is
/// refused unless `allow_unstable`.
pub fn time_step(
    ls: &LoadedScene,
    table: &MaterialTable,
    requested: Option<f64>,
    allow_unstable: bool,
) -> Result<TimeStep, StageError> {
    let s = &ls.scene;
    let d = diameters(s);
    let pm = &table.materials[PARTICLE_MATERIAL as usize];
    let r_min = 0.5 * d.min_m();
    let t_r = rayleigh_time_step(
        r_min,
        pm.density_kg_m3,
        pm.shear_modulus_pa(),
        pm.poisson_ratio,
    );
    let cohesion = s.dem.cohesion != "none";
    let area = CohesionArea::from_name(&s.dem.cohesion_area).map_err(|e| {
        StageError::bad_input(format!("{}: [dem] cohesion_area: {e}", ls.path.display()))
    })?;
    let law = CohesionKind::from_name(&s.dem.cohesion).map_err(|e| {
        StageError::bad_input(format!("{}: [dem] cohesion: {e}", ls.path.display()))
    })?;
    let pp = format!("{0}-{0}", s.materials.particle);
    let gamma_pp = table
        .interaction(PARTICLE_MATERIAL as usize, PARTICLE_MATERIAL as usize)
        .surface_energy_j_m2;
    if law == CohesionKind::Jkr && gamma_pp <= 0.0 {
        return Err(StageError::bad_input(format!(
            "{}: [dem] cohesion = \"jkr\" with interaction.{pp}.surface_energy_j_m2 = {gamma_pp} \
             in {}: allowed: a surface energy > 0 J/m^2 for the grains (JKR without one is \
             Hertz alone: choose cohesion = \"none\" for that)",
            ls.path.display(),
            s.materials.file,
        )));
    }
    let params = StabilityParams {
        cohesion_area: area,
        cohesion_law: law,
        implicit_damping: s.dem.damping == "implicit",
        ..StabilityParams::for_bed(
            pm.clone(),
            *table.interaction(PARTICLE_MATERIAL as usize, PARTICLE_MATERIAL as usize),
            r_min,
            cohesion,
            s.settle.initial_depth_m.max(2.0 * d.mean_m),
        )
    };
    let analysis = analyse(&params);
    let resting = resting_overlap(
        table,
        &analysis,
        r_min,
        cohesion,
        area,
        law,
        s.air.gravity_m_s2,
    );
    if resting.max_ratio().is_nan() || resting.max_ratio() > MAX_RESTING_OVERLAP_RATIO {
        let (what, ratio) = if resting.grain_ratio >= resting.wall_ratio {
            (
                "between two grains (cohesion and the overburden)",
                resting.grain_ratio,
            )
        } else {
            ("of a grain on a wall", resting.wall_ratio)
        };
        let pw = format!("{}-{}", s.materials.particle, s.materials.wall);
        if law == CohesionKind::Jkr {
            return Err(StageError::bad_input(format!(
                "{}: [dem] cohesion = \"jkr\" with interaction.{pp}.surface_energy_j_m2 = {} and \
                 interaction.{pw}.surface_energy_j_m2 = {} ({}) imply a resting overlap {what} of \
                 {ratio:.3} of the radius; allowed: at most {MAX_RESTING_OVERLAP_RATIO} (Hertz \
                 contact); lower the surface energy or stiffen the snow (Young's modulus)",
                ls.path.display(),
                gamma_pp,
                table
                    .interaction(PARTICLE_MATERIAL as usize, WALL_MATERIAL as usize)
                    .surface_energy_j_m2,
                s.materials.file,
            )));
        }
        return Err(StageError::bad_input(format!(
            "{}: [dem] cohesion = \"{}\", cohesion_area = \"{}\" with \
             interaction.{pp}.cohesion_energy_density_j_m3 = {} and interaction.{pw}.\
             cohesion_energy_density_j_m3 = {} ({}) imply a resting overlap {what} of {ratio:.3} \
             of the radius; allowed: at most {MAX_RESTING_OVERLAP_RATIO} (Hertz contact); lower \
             K, choose a smaller area, or stiffen the snow (Young's modulus)",
            ls.path.display(),
            s.dem.cohesion,
            s.dem.cohesion_area,
            table
                .interaction(PARTICLE_MATERIAL as usize, PARTICLE_MATERIAL as usize)
                .cohesion_energy_density_j_m3,
            table
                .interaction(PARTICLE_MATERIAL as usize, WALL_MATERIAL as usize)
                .cohesion_energy_density_j_m3,
            s.materials.file,
        )));
    }
    if !(analysis.critical_fraction.is_finite() && analysis.critical_fraction > 0.0) {
        return Err(StageError::bad_input(format!(
            "{}: the stability analysis finds no stable DEM step for [materials] particle = \"{}\" \
             in {} with [dem] cohesion = \"{}\", cohesion_area = \"{}\", damping = \"{}\" \
             (critical fraction {} of the Rayleigh step {:.3e} s; resting overlap {:.3e} m); \
             allowed: a material set whose critical fraction is finite and > 0",
            ls.path.display(),
            s.materials.particle,
            s.materials.file,
            s.dem.cohesion,
            s.dem.cohesion_area,
            s.dem.damping,
            analysis.critical_fraction,
            t_r,
            analysis.delta_rest_m
        )));
    }
    let (fraction, origin) = match requested.or(s.dem.dt_fraction) {
        None => (analysis.safe_fraction, "chosen by the stability analysis (safe fraction)".to_string()),
        Some(f) if f > analysis.critical_fraction && !allow_unstable => {
            return Err(StageError::bad_input(format!(
                "{}: dt_fraction {f} of the Rayleigh step ({:.3e} s) is above the critical fraction {:.4} that \
                 the {} contact allows (resting overlap {:.2e} m, stiffness {:.3e} N/m); allowed: up to {:.4} \
                 (safe: {:.4}), or pass --allow-unstable",
                ls.path.display(),
                t_r,
                analysis.critical_fraction,
                if cohesion { "cohesive" } else { "non-cohesive" },
                analysis.delta_rest_m,
                analysis.s_n,
                analysis.critical_fraction,
                analysis.safe_fraction
            )))
        }
        Some(f) => (f, "requested".to_string()),
    };
    Ok(TimeStep {
        rayleigh_s: t_r,
        fraction,
        dt_s: fraction * t_r,
        analysis,
        origin,
        resting,
    })
}

/// The resting overlaps of the scene's laws (see [`RestingOverlap`]).
pub fn resting_overlap(
    table: &MaterialTable,
    analysis: &StabilityAnalysis,
    r_min_m: f64,
    cohesion: bool,
    area: CohesionArea,
    law: CohesionKind,
    gravity_m_s2: f64,
) -> RestingOverlap {
    let (p, w) = (PARTICLE_MATERIAL as usize, WALL_MATERIAL as usize);
    let pm = &table.materials[p];
    let jkr = law == CohesionKind::Jkr;
    let k = if cohesion && !jkr {
        table.interaction(p, w).cohesion_energy_density_j_m3
    } else {
        0.0
    };
    let on_wall = CohesiveContact {
        e_star: table.pair(p, w).e_star,
        r_i: r_min_m,
        r_j: 0.0,
        k_coh_j_m3: k,
        area,
        surface_energy_j_m2: if cohesion && jkr {
            table.interaction(p, w).surface_energy_j_m2
        } else {
            0.0
        },
    };
    let weight =
        pm.density_kg_m3 * 4.0 / 3.0 * std::f64::consts::PI * r_min_m.powi(3) * gravity_m_s2;
    RestingOverlap {
        grain_ratio: analysis.delta_rest_m / r_min_m,
        wall_ratio: on_wall.resting_overlap(weight) / r_min_m,
    }
}

/// The blow-up detector's limits: the defaults, with the kinetic-energy floor per particle
/// scaled by the l^3 grains of a parcel (the same grain speed; l = 1 leaves it unchanged) and
/// the overlap limit above the scene's own resting overlap ([`RestingOverlap::overlap_limit`]):
/// a fixed 0.1 R fires on a bed at rest once cohesion holds its contacts deeper than that.
pub fn blowup_limits(s: &Scene, dt: &TimeStep) -> BlowupLimits {
    let d = BlowupLimits::default();
    BlowupLimits {
        ke_floor_j: d.ke_floor_j * coarse_grain(s).grains_per_parcel(),
        max_overlap_ratio: dt.resting.overlap_limit(),
        ..d
    }
}

/// The limits of the coupled run, where the wind legitimately accelerates a bed at rest by
/// orders of magnitude in one window: the kinetic-energy growth test counts only once the
/// mean grain moves at a tenth of the reference wind speed v_b (0.5 m (0.1 v_b)^2 per
/// particle, 1.2e-6 J for a 3 mm grain at 24 m/s). The default floor (a grain at 0.07 m/s)
/// tripped at the onset of erosion on the quick roof; a numerical blow-up still grows past
/// this floor within a window.
///
/// The overlap test allows what a grain of this soft snow reaches when the wind throws it
/// at a rigid wall at v_b: the Hertz peak overlap of a sphere on a half-space,
/// delta/R = (5 pi rho v^2 / (4 E*))^(2/5), E* = E / (1 - nu^2) (Johnson 1985, Sect. 11.4;
/// independent of R, so of coarse graining), with a margin of 1.2, never below the default
/// 0.1 and at most 0.9. For Zhao et al.'s snow (E = 2.86e5 Pa, 30 kg/m^3) 0.1 is reached
/// at 2.9 m/s: Case 1 (l = 2) stopped at t = 0.26 s on a parcel at 0.104 against the step's
/// wall. At 24 m/s that is 0.66, plus the snap-in swing of the resting overlap (0.68 for the
/// paper's Hertz area, 0.9 at most); a numerical blow-up grows past any of these.
pub fn coupled_blowup_limits(s: &Scene, particle: &Material, dt: &TimeStep) -> BlowupLimits {
    let b = blowup_limits(s, dt);
    let d = diameters(s).mean_m;
    let m = particle.density_kg_m3 * std::f64::consts::PI / 6.0 * d * d * d;
    let v = 0.1 * s.inlet.reference_speed_m_s;
    BlowupLimits {
        ke_floor_j: b.ke_floor_j.max(0.5 * m * v * v),
        // An impact into a cohesive contact goes deeper by the cohesion's own pull: the two
        // excursions add.
        max_overlap_ratio: (1.2 * wall_impact_overlap_ratio(particle, s.inlet.reference_speed_m_s)
            + SNAP_IN_FACTOR * dt.resting.max_ratio())
        .clamp(b.max_overlap_ratio, 0.9),
        ..b
    }
}

/// Hertz peak overlap / radius of a sphere of `m` hitting a rigid half-space at `v_m_s`.
pub fn wall_impact_overlap_ratio(m: &Material, v_m_s: f64) -> f64 {
    let e_star = m.youngs_modulus_pa / (1.0 - m.poisson_ratio * m.poisson_ratio);
    (5.0 * std::f64::consts::PI * m.density_kg_m3 * v_m_s * v_m_s / (4.0 * e_star)).powf(0.4)
}

/// An empty world of the scene: walls, materials, domain from the mesh, seeded generator.
pub fn empty_world(
    ls: &LoadedScene,
    grid: &Grid,
    table: MaterialTable,
    dt: &TimeStep,
) -> Result<World, StageError> {
    let s = &ls.scene;
    let g = &s.geometry;
    let contact = ContactModelSpec::from_names(
        &s.dem.contact,
        &s.dem.cohesion,
        &s.dem.rolling,
        s.dem.clip_attractive,
    )
    .and_then(|c| c.with_cohesion_reading(&s.dem.friction_normal_force, &s.dem.cohesion_area))
    .map_err(|e| StageError::bad_input(format!("{}: [dem]: {e}", ls.path.display())))?;
    let config = DemConfig {
        dt_s: dt.dt_s,
        gravity_m_s2: [0.0, 0.0, -s.air.gravity_m_s2],
        domain: Domain {
            x_min: grid.xf[0],
            x_max: grid.xf[grid.nx()],
            z_min: grid.zf[0] - 0.1,
            z_max: grid.zf[grid.nz()],
            span_m: grid.span_m,
        },
        skin_m: s.dem.skin_fraction * diameters(s).mean_m,
        skin_horizon_steps: s.dem.skin_horizon_steps,
        partial_rebuild_share: s.dem.partial_rebuild_share,
        contact,
        blowup: blowup_limits(s, dt),
        implicit_damping: s.dem.damping == "implicit",
    };
    // One wall per block: a grain meets every face and every roof, a parapet's both sides too.
    let walls = ground_and_blocks(
        g.building()
            .blocks
            .iter()
            .map(|b| [b.x0_m, b.x1_m, b.base_m, b.height_m]),
        WALL_MATERIAL,
    );
    World::new(config, table, walls, DemRng::new(s.particles.seed, 0))
        .map_err(StageError::bad_input)
}
