//! The coupled step: the DEM sub-steps between two air steps, the exchange of momentum and
//! volume, the bookkeeping of each step.

use super::*;

impl CoupledRun {
    pub(super) fn gather(&mut self) {
        let p = &self.world.particles;
        let n = p.len();
        let [v0, v1, v2] = &mut self.v;
        for b in [&mut self.x, &mut self.z, &mut self.r, v0, v1, v2] {
            b.resize(n, 0.0);
        }
        for i in 0..n {
            self.x[i] = p.pos[i][0];
            self.z[i] = p.pos[i][2];
            self.r[i] = p.radius[i];
            for c in 0..3 {
                self.v[c][i] = p.vel[i][c];
            }
        }
    }

    /// Air-only steps with the particles held still, so that the no-snow air adapts to the bed's
    /// drag before the grains feel it (`couple.spinup_time_s`). Not counted in the clock.
    pub fn spin_up(&mut self, time_s: f64) -> Result<u64, StageError> {
        let n = (time_s / self.dt_cfd()).round() as u64;
        for _ in 0..n {
            self.coupled_step(false)?;
        }
        // the spin-up is initialisation: the run's clock and diagnostics start after it
        self.series = columns();
        self.flow.time = 0.0;
        self.flow.steps = 0;
        self.record(0.0, 0.0, 0.0);
        Ok(n)
    }

    /// One CFD step and its n DEM sub-steps.
    pub fn advance(&mut self) -> Result<(), StageError> {
        self.coupled_step(true)
    }

    pub(super) fn coupled_step(&mut self, move_particles: bool) -> Result<(), StageError> {
        let step_no = self.clock.coupling_counter;
        let t_c = Instant::now();
        self.gather();
        let num = |what: &str, e: &dyn std::fmt::Display| {
            StageError::numerical(format!("CFD step {step_no} ({what}): {e}"))
        };
        self.coupler
            .update_void_fraction(&self.grid, &self.x, &self.z, &self.r)
            .map_err(|e| num("void fraction", &e))?;
        self.flow
            .alpha_f
            .copy_from_slice(&self.coupler.void_fraction.alpha_f);
        if self.flow.steps == 0 {
            // The bed was on the roof before the wind: the no-snow precursor's alpha_F = 1 must
            // not enter d(alpha_F)/dt of Eq. (1) as the bed appearing within one step. That
            // mass sink of (1 - 0.44)/dt_cfd in every bed cell drove a cell Courant number of 34
            // at the first spin-up step of Case 1. Later steps see only real changes.
            self.flow.alpha_f_old.copy_from_slice(&self.flow.alpha_f);
        }
        self.coupler
            .update_pressure_gradient(&self.grid, &self.flow.p)
            .map_err(|e| num("pressure gradient", &e))?;
        let ps = ParticleState {
            x: &self.x,
            z: &self.z,
            radius: &self.r,
            v: [&self.v[0], &self.v[1], &self.v[2]],
        };
        self.coupler
            .particle_forces(&self.grid, &self.flow.u, &self.flow.w, &ps, None)
            .map_err(|e| num("particle forces", &e))?;
        let dt_cfd = self.dt_cfd();
        if let (true, Some(drw)) = (move_particles, self.dispersion.as_mut()) {
            // The walk needs k, epsilon and the eddy crossing time at each particle: slip and
            // tau_p = m / beta from the mean-flow forces just computed; then the forces again
            // with the fluctuation held for this CFD step (the DEM sub-steps see it unchanged).
            let p = &self.world.particles;
            let n = p.len();
            let t = &mut self.turb;
            for b in [&mut t.k, &mut t.eps, &mut t.slip, &mut t.tau_p] {
                b.resize(n, 0.0);
            }
            self.coupler.at_particles(&self.flow.k, 0.0, &mut t.k);
            self.coupler.at_particles(&self.flow.eps, 0.0, &mut t.eps);
            let f = &self.coupler.forces;
            for i in 0..n {
                let rel = [
                    f.u_fluid[0][i] - self.v[0][i],
                    -self.v[1][i],
                    f.u_fluid[1][i] - self.v[2][i],
                ];
                t.slip[i] = (rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]).sqrt();
                // no drag (outside the air): no crossing limit
                t.tau_p[i] = if f.beta[i] > 0.0 {
                    p.mass[i] / f.beta[i]
                } else {
                    0.0
                };
            }
            drw.sync_ids(&p.id);
            drw.update(dt_cfd, &t.k, &t.eps, Some((&t.slip, &t.tau_p)))
                .map_err(|e| num("turbulent dispersion", &e))?;
            // grains held in the bed feel no fluctuation (BedScreening)
            t.contacts.update(
                &p.pos,
                &p.radius,
                &self.world.walls,
                self.world.config.domain.span_m,
            );
            drw.screened_fluct(
                &self.coupler.void_fraction.alpha_f_particle,
                &t.contacts.touching,
                &mut t.fluct,
            )
            .map_err(|e| num("turbulent dispersion", &e))?;
            let [fx, fy, fz] = &t.fluct;
            self.coupler
                .particle_forces(
                    &self.grid,
                    &self.flow.u,
                    &self.flow.w,
                    &ps,
                    Some([fx, fy, fz]),
                )
                .map_err(|e| num("particle forces", &e))?;
        }
        let f = &self.coupler.forces;
        if move_particles {
            // Drag held over the n DEM sub-steps overshoots when beta dt_cfd / m is large.
            DragGuard::default()
                .check(&f.beta, &self.world.particles.mass, dt_cfd)
                .into_result(step_no)
                .map_err(|e| num("drag guard", &e))?;
        }
        for (i, fe) in self.world.particles.f_ext.iter_mut().enumerate() {
            *fe = [
                f.drag[0][i] + f.pressure[0][i],
                f.drag[1][i],
                f.drag[2][i] + f.pressure[1][i],
            ];
        }
        let ex = self
            .coupler
            .exchange(&self.grid, &self.flow.u, &self.flow.w)
            .map_err(|e| num("momentum exchange", &e))?;
        self.fill_sources();
        let drag = ex.particle_drag;
        self.timings.coupling_s += t_c.elapsed().as_secs_f64();

        // The sub-steps hold the forces computed above, and the air step reads only the
        // exchange's sources, alpha_F and its own state, so neither needs the other's result: the DEM runs beside the
        // air's serial step, on the threads the air leaves free. Each keeps its bits (the
        // DEM's sums do not depend on the threads it gets), and `air_s` and `dem_s` overlap.
        let (solver, flow, world, n_sub) = (
            &mut self.solver,
            &mut self.flow,
            &mut self.world,
            self.n_sub,
        );
        let ((air, air_time), (dem, dem_time)) = rayon::join(
            || {
                let t = Instant::now();
                (solver.step(flow, dt_cfd), t.elapsed())
            },
            || {
                let t = Instant::now();
                let mut r = Ok(());
                if move_particles {
                    for _ in 0..n_sub {
                        if let Err(e) = world.step() {
                            r = Err(e);
                            break;
                        }
                    }
                }
                (r, t.elapsed())
            },
        );
        self.timings.air_s += air_time.as_secs_f64();
        self.timings.dem_s += dem_time.as_secs_f64();
        let rep = air.map_err(|e| num("air", &e))?;
        // The transient air never diverges at large steps, it silently loses accuracy (the
        // stability map, validation/stability/stability-cfd.md): refuse such a step by name.
        check_courant(rep.cfl, MAX_COURANT, step_no, dt_cfd).map_err(|e| num("air", &e))?;
        // What the grains get against what the air took at its new velocity (criterion (0)).
        let taken = self.coupler.exchange.air_force(&self.flow.u, &self.flow.w);
        let imbalance = crate::coupling::momentum_imbalance(drag, taken, ex.lost);

        if !move_particles {
            return Ok(());
        }
        dem.map_err(|e| StageError::numerical(format!("{e} (during CFD step {step_no})")))?;
        let t_d = Instant::now();
        if let Some(inflow) = self.inflow.as_mut() {
            let (lo, hi) = (inflow.params.box_min, inflow.params.box_max);
            let reach =
                inflow.params.d_mean_m + 2.0 * inflow.params.d_trunc_sigma * inflow.params.d_std_m;
            let p = &self.world.particles;
            self.occupied.clear();
            for i in 0..p.len() {
                let c = p.pos[i];
                if c[0] > lo[0] - reach
                    && c[0] < hi[0] + reach
                    && c[2] > lo[2] - reach
                    && c[2] < hi[2] + reach
                {
                    self.occupied.push([c[0], c[1], c[2], p.radius[i]]);
                }
            }
            inflow.step_clear_of(dt_cfd, &mut self.inserted, &self.occupied);
            let ins = &self.inserted;
            for j in 0..ins.len() {
                let id = self
                    .world
                    .add_particle(
                        [ins.x[j], ins.y[j], ins.z[j]],
                        ins.radius[j],
                        PARTICLE_MATERIAL,
                    )
                    .map_err(|e| num("inflow", &e))?;
                let _ = id;
            }
            if !ins.is_empty() {
                self.world.invalidate();
            }
        }
        self.timings.dem_s += t_d.elapsed().as_secs_f64();
        self.clock.coupling_counter += 1;
        self.clock.step += self.n_sub as u64;
        self.clock.time_s = self.clock.coupling_counter as f64 * dt_cfd;
        self.record(imbalance, drag[0], rep.cfl);
        Ok(())
    }

    /// The air's momentum source per unit volume from the exchange's face forces.
    pub(super) fn fill_sources(&mut self) {
        let src = &mut self.flow.source;
        self.coupler.exchange.per_unit_volume(
            &self.grid,
            &mut src.u_explicit,
            &mut src.u_beta,
            &mut src.w_explicit,
            &mut src.w_beta,
        );
    }

    /// Counts of the particle balance: (on roof, airborne, removed, inserted); on the roof by
    /// [`Roof::holds`], airborne every other grain still in the domain.
    pub fn balance(&mut self) -> (u64, u64, u64, u64) {
        let p = &self.world.particles;
        self.balance_contacts.update(
            &p.pos,
            &p.radius,
            &self.world.walls,
            self.world.config.domain.span_m,
        );
        let touching = &self.balance_contacts.touching;
        let on_roof = (0..p.len())
            .filter(|&i| self.roof.holds(p.pos[i], p.vel[i], touching[i]))
            .count() as u64;
        let inserted = self.inflow.as_ref().map_or(0, |f| f.inserted_total());
        (
            on_roof,
            p.len() as u64 - on_roof,
            self.world.removed - self.removed_before,
            inserted,
        )
    }

    pub fn initial_particles(&self) -> u64 {
        self.initial
    }

    pub(super) fn record(&mut self, imbalance: f64, drag_x: f64, cfl: f64) {
        let (on_roof, airborne, removed, inserted) = self.balance();
        let p = &self.world.particles;
        let ke: f64 = (0..p.len())
            .map(|i| 0.5 * p.mass[i] * p.vel[i].iter().map(|v| v * v).sum::<f64>())
            .sum();
        let ke_mean = if p.is_empty() {
            0.0
        } else {
            ke / p.len() as f64
        };
        let u_max = self
            .flow
            .u
            .iter()
            .chain(&self.flow.w)
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let a_min = self.flow.alpha_f.iter().fold(1.0f64, |m, &a| m.min(a));
        self.series.push(&[
            self.clock.time_s,
            on_roof as f64,
            airborne as f64,
            removed as f64,
            inserted as f64,
            ke_mean,
            u_max,
            a_min,
            imbalance,
            drag_x,
            cfl,
            self.inflow.as_ref().map_or(0.0, |i| i.deferred() as f64),
        ]);
    }
}
