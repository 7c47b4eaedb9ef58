//! The bed + flow scene of the coupled axes: a packed bed of the paper's snow grains (3 mm,
//! 30 kg/m^3, Table 1; cohesion off, so that the bed can lift at Ergun's minimum fluidisation
//! velocity) in a 2D channel on a 4 mm grid, air through it at a uniform superficial speed U.
//! Gravity points along -x, against the flow: the channel is a fluidisation column laid on its
//! side (the air solver's inlet is on the west side only). The bed rests on a distributor, a DEM
//! wall the air passes through (it is not in the CFD grid's solid mask).
//!
//! One coupled step is the coupled stage's (`stages::couple`, Sect. 3.6): void fraction (Eqs.
//! 13-14), drag + pressure-gradient force + buoyancy on the grains from this step's air, the
//! reaction on the air (Eq. 5) from the same kernel weights, one transient air step with alpha_F
//! in its equations (Eqs. 1, 3), then n DEM steps with the fluid forces held.

use snowdrift::cfd::{
    BoundaryConditions, CfdSolver, Fluid, InletProfile, Laminar, Settings, SideBc, Turbulence,
};
use snowdrift::coupling::guard::DragGuard;
use snowdrift::coupling::{Coupler, CouplingConfig, FluidProps, ParticleState};
use snowdrift::dem::blowup::BlowupLimits;
use snowdrift::dem::contact::ContactModelSpec;
use snowdrift::dem::integrator::{rayleigh_time_step, DemConfig};
use snowdrift::dem::material::{Material, MaterialTable};
use snowdrift::dem::rng::DemRng;
use snowdrift::dem::settle::{fill_lattice, FillRegion, FillSpec};
use snowdrift::dem::walls::{Domain, Wall, WallShape};
use snowdrift::dem::{CohesionKind, DiameterDistribution, World};
use snowdrift::mesh::Grid;

pub const AIR: FluidProps = FluidProps {
    rho: 1.225,
    mu: 1.79e-5,
};
pub const G: f64 = 9.81;
/// Channel: 0.16 m long (x), 0.032 m wide (z), 40 x 8 cells of 4 mm; slab span 0.011 m.
const LX: f64 = 0.16;
const LZ: f64 = 0.032;
const SPAN: f64 = 0.011;
/// Distributor face [m].
pub const X_DIST: f64 = 0.032;
const N_GRAINS: usize = 400;
/// DEM step as a fraction of T_R at the mean radius (half the cohesionless critical 0.19).
pub const DT_FRACTION: f64 = 0.1;

/// Ergun (1952) pressure gradient [Pa/m] through a bed of porosity `eps`, grain diameter `d`, at
/// superficial speed `u`: 150 mu (1-eps)^2 U / (eps^3 d^2) + 1.75 rho (1-eps) U^2 / (eps^3 d).
pub fn ergun(eps: f64, d: f64, u: f64) -> f64 {
    150.0 * AIR.mu * (1.0 - eps).powi(2) * u / (eps.powi(3) * d * d)
        + 1.75 * AIR.rho * (1.0 - eps) * u * u / (eps.powi(3) * d)
}

pub struct Column {
    /// The settled bed (no air).
    pub world: World,
    /// Bed length along x, porosity, buoyant weight per flow area [Pa].
    pub bed_len_m: f64,
    pub eps: f64,
    pub weight_pa: f64,
    pub d_m: f64,
    pub settle_s: f64,
}

#[derive(Clone, Debug)]
pub struct ColumnParams {
    pub drag: String,
    pub alpha_min: f64,
    pub n_sub: u32,
    pub u_sup_m_s: f64,
    /// Coupled time after the air-only spin-up [s].
    pub t_end_s: f64,
    /// Use the drag-relaxation guard (`coupling::guard`).
    pub guard: bool,
    /// The DEM's kinetic-energy growth test on (the stage's default) or off.
    pub ke_test: bool,
    /// CFD cell size [m] (square cells).
    pub cell_m: f64,
}

#[derive(Clone, Debug, Default)]
pub struct ColumnResult {
    /// The detector's message (quantity and step), if one fired.
    pub failure: Option<String>,
    pub cfd_steps: u64,
    /// Pressure drop across the bed's settled extent / its length [Pa/m], and Ergun's over the
    /// same columns at their porosities.
    pub dp_per_l: f64,
    pub ergun: f64,
    /// Pressure drop x flow area / buoyant weight of the bed (1 when fluidised).
    pub dp_over_weight: f64,
    /// Grains moved more than one diameter downstream of their settled place.
    pub lifted_fraction: f64,
    pub rms_speed: f64,
    pub max_speed: f64,
    /// Largest beta dt_cfd / m over grains and steps (the explicit drag's stability number).
    pub drag_number_max: f64,
    /// Largest alpha_P over cells, and the share of bed cells where alpha_min applied (last step).
    pub alpha_p_max: f64,
    pub floored_cells: usize,
    pub wall_s: f64,
}

fn dem_config(dt_s: f64, d: &DiameterDistribution) -> DemConfig {
    DemConfig {
        dt_s,
        gravity_m_s2: [-G, 0.0, 0.0],
        domain: Domain {
            x_min: -0.05,
            x_max: LX + 0.05,
            z_min: -0.05,
            z_max: LZ + 0.05,
            span_m: SPAN,
        },
        skin_m: 0.1 * d.mean_m,
        skin_horizon_steps: 0,
        partial_rebuild_share: 0.0,
        contact: ContactModelSpec {
            cohesion: CohesionKind::None,
            ..Default::default()
        },
        blowup: BlowupLimits::default(),
        implicit_damping: false,
    }
}

impl Column {
    pub fn build() -> Self {
        let t0 = std::time::Instant::now();
        let snow = Material::snow_zhao2016();
        let d = DiameterDistribution::zhao2016();
        let t_r = rayleigh_time_step(
            0.5 * d.mean_m,
            snow.density_kg_m3,
            snow.shear_modulus_pa(),
            snow.poisson_ratio,
        );
        let walls = vec![
            Wall {
                shape: WallShape::PlaneZ { z_m: 0.0 },
                material: 1,
            },
            Wall {
                shape: WallShape::BoxXZ {
                    x0: -0.1,
                    x1: LX + 0.1,
                    z0: LZ,
                    z1: LZ + 0.1,
                },
                material: 1,
            },
            // the distributor: a DEM wall only, the air passes it
            Wall {
                shape: WallShape::BoxXZ {
                    x0: X_DIST - 0.01,
                    x1: X_DIST,
                    z0: -0.1,
                    z1: LZ + 0.1,
                },
                material: 1,
            },
        ];
        let mut world = World::new(
            dem_config(DT_FRACTION * t_r, &d),
            MaterialTable::zhao2016(),
            walls,
            DemRng::new(11, 0),
        )
        .unwrap();
        // a slab along x, falling onto the distributor under the -x gravity
        fill_lattice(
            &mut world,
            &FillSpec {
                region: FillRegion {
                    x0_m: X_DIST,
                    x1_m: LX - 0.01,
                    z0_m: 0.0,
                    z1_m: LZ,
                },
                n_particles: N_GRAINS,
                diameters: d,
                material: 0,
                spacing_factor: 1.05,
                jitter: 0.9,
            },
        )
        .unwrap();
        let steps = (0.4 / world.config.dt_s) as u64;
        world.run(steps).unwrap();
        let p = &world.particles;
        let front = (0..p.len())
            .map(|i| p.pos[i][0] + p.radius[i])
            .fold(0.0f64, f64::max);
        let vp: f64 = (0..p.len())
            .map(|i| 4.0 / 3.0 * std::f64::consts::PI * p.radius[i].powi(3))
            .sum();
        let mass: f64 = p.mass.iter().sum();
        let bed_len = front - X_DIST;
        let eps = 1.0 - vp / (bed_len * LZ * SPAN);
        let weight_pa = (mass - AIR.rho * vp) * G / (LZ * SPAN);
        Column {
            world,
            bed_len_m: bed_len,
            eps,
            weight_pa,
            d_m: d.mean_m,
            settle_s: t0.elapsed().as_secs_f64(),
        }
    }

    /// Ergun's minimum fluidisation speed: Ergun(eps, U) L = buoyant weight per area.
    pub fn u_mf(&self) -> f64 {
        let target = self.weight_pa / self.bed_len_m;
        let (mut lo, mut hi) = (0.0, 10.0);
        for _ in 0..100 {
            let m = 0.5 * (lo + hi);
            if ergun(self.eps, self.d_m, m) < target {
                lo = m
            } else {
                hi = m
            }
        }
        0.5 * (lo + hi)
    }

    pub fn run(&self, prm: &ColumnParams) -> ColumnResult {
        let t0 = std::time::Instant::now();
        let mut res = ColumnResult::default();
        let r = self.run_inner(prm, &mut res);
        if let Err(e) = r {
            res.failure = Some(e);
        }
        res.wall_s = t0.elapsed().as_secs_f64();
        res
    }

    fn run_inner(&self, prm: &ColumnParams, res: &mut ColumnResult) -> Result<(), String> {
        let grid = &Grid::uniform(
            (LX / prm.cell_m).round() as usize,
            (LZ / prm.cell_m).round() as usize,
            LX,
            LZ,
            SPAN,
        );
        let mut world = self.world.clone();
        if !prm.ke_test {
            world.config.blowup.ke_growth_factor = f64::INFINITY;
        }
        let mut cfg = CouplingConfig::from_names("divided", &prm.drag, "secant", prm.alpha_min)
            .map_err(|e| e.to_string())?;
        cfg.fluid = AIR;
        cfg.gravity = [-G, 0.0];
        let mut cp = Coupler::new(cfg);
        let bc = BoundaryConditions {
            west: SideBc::Inlet(InletProfile::uniform(grid, prm.u_sup_m_s, 0.0, 0.0)),
            east: SideBc::Outlet { pressure_pa: 0.0 },
            south: SideBc::Symmetry,
            north: SideBc::Symmetry,
        };
        let fluid = Fluid {
            rho: AIR.rho,
            nu: AIR.mu / AIR.rho,
        };
        let mut sv = CfdSolver::new(
            grid.clone(),
            bc,
            fluid,
            Turbulence::Laminar(Laminar),
            Settings::default(),
        )
        .map_err(|e| e.to_string())?;
        let mut s = sv.initial_state();
        let dt_cfd = world.config.dt_s * prm.n_sub as f64;
        let guard = DragGuard::default();
        let start: Vec<f64> = world.particles.pos.iter().map(|p| p[0]).collect();
        let n = world.particles.len();
        let (mut x, mut z, mut rad) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut v = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        // 0.02 s of air with the grains held (the stage's spin-up), then the coupled run
        let n_spin = (0.02 / dt_cfd).ceil() as u64;
        let n_run = (prm.t_end_s / dt_cfd).ceil() as u64;
        let mut first = true;
        for step in 0..n_spin + n_run {
            let moving = step >= n_spin;
            let step_no = step.saturating_sub(n_spin);
            let num =
                |what: &str, e: &dyn std::fmt::Display| format!("CFD step {step_no} ({what}): {e}");
            let p = &world.particles;
            if p.len() != n {
                return Err(format!(
                    "CFD step {step_no}: {} grains left the domain",
                    n - p.len()
                ));
            }
            for i in 0..n {
                x[i] = p.pos[i][0];
                z[i] = p.pos[i][2];
                rad[i] = p.radius[i];
                for c in 0..3 {
                    v[c][i] = p.vel[i][c];
                }
            }
            let vs = cp
                .update_void_fraction(grid, &x, &z, &rad)
                .map_err(|e| num("void fraction", &e))?;
            res.alpha_p_max = vs.alpha_p_max;
            res.floored_cells = vs.floored_cells;
            s.alpha_f.copy_from_slice(&cp.void_fraction.alpha_f);
            if first {
                s.alpha_f_old.copy_from_slice(&cp.void_fraction.alpha_f);
                first = false;
            }
            cp.update_pressure_gradient(grid, &s.p)
                .map_err(|e| num("pressure gradient", &e))?;
            let ps = ParticleState {
                x: &x,
                z: &z,
                radius: &rad,
                v: [&v[0], &v[1], &v[2]],
            };
            cp.particle_forces(grid, &s.u, &s.w, &ps, None)
                .map_err(|e| num("particle forces", &e))?;
            let f = &cp.forces;
            if moving {
                let chk = guard.check(&f.beta, &world.particles.mass, dt_cfd);
                res.drag_number_max = res.drag_number_max.max(chk.max_number);
                if prm.guard {
                    chk.into_result(step_no)
                        .map_err(|e| num("drag guard", &e))?;
                }
            }
            for (i, fe) in world.particles.f_ext.iter_mut().enumerate() {
                *fe = [
                    f.drag[0][i] + f.pressure[0][i],
                    f.drag[1][i],
                    f.drag[2][i] + f.pressure[1][i],
                ];
            }
            cp.exchange(grid, &s.u, &s.w)
                .map_err(|e| num("momentum exchange", &e))?;
            let src = &mut s.source;
            cp.exchange.per_unit_volume(
                grid,
                &mut src.u_explicit,
                &mut src.u_beta,
                &mut src.w_explicit,
                &mut src.w_beta,
            );
            sv.step(&mut s, dt_cfd).map_err(|e| num("air", &e))?;
            if moving {
                for _ in 0..prm.n_sub {
                    world
                        .step()
                        .map_err(|e| format!("{e} (during CFD step {step_no})"))?;
                }
                res.cfd_steps = step_no + 1;
            }
        }
        // The drop between the columns either side of the bed's settled extent, against Ergun
        // integrated over the columns between them at each column's mean alpha_P (unfloored,
        // the bed's real porosity; Ergun is strongly non-linear in it).
        let nx = grid.nx();
        let col = |xq: f64| ((xq / LX) * nx as f64).floor() as usize;
        let col_p = |i: usize| -> f64 {
            (0..grid.nz()).map(|k| s.p[grid.idx(i, k)]).sum::<f64>() / grid.nz() as f64
        };
        let (ia, ib) = (col(X_DIST) - 2, col(X_DIST + self.bed_len_m) + 2);
        let dp = col_p(ia) - col_p(ib);
        let ap = &cp.void_fraction.alpha_p;
        let mut pred = 0.0;
        for i in ia..=ib {
            let a: f64 = (0..grid.nz()).map(|k| ap[grid.idx(i, k)]).sum::<f64>() / grid.nz() as f64;
            let w = if i == ia || i == ib { 0.5 } else { 1.0 };
            if a > 0.0 {
                pred += w * grid.dx(i) * ergun(1.0 - a, self.d_m, prm.u_sup_m_s);
            }
        }
        let l = grid.xc(ib) - grid.xc(ia);
        res.dp_per_l = dp / l;
        res.ergun = pred / l;
        let p = &world.particles;
        let total: f64 = col_p(0) - col_p(nx - 1);
        res.dp_over_weight = total / self.weight_pa;
        let moved = (0..p.len())
            .filter(|&i| p.pos[i][0] - start[i] > self.d_m)
            .count();
        res.lifted_fraction = moved as f64 / p.len() as f64;
        let (mut v2, mut vmax) = (0.0, 0.0f64);
        for vel in &p.vel {
            let q = vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2];
            v2 += q;
            vmax = vmax.max(q.sqrt());
        }
        res.rms_speed = (v2 / p.len() as f64).sqrt();
        res.max_speed = vmax;
        Ok(())
    }
}
