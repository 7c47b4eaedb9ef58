//! A coupled run's state: made from the bed and the no-snow air, restored from a restart, and
//! written as a restart or a snapshot.

use super::*;

impl CoupledRun {
    pub fn dt_cfd(&self) -> f64 {
        self.dt.dt_s * self.n_sub as f64
    }

    /// Coupling configuration from the scene: its models, air, gravity and alpha_F floor.
    pub(super) fn coupler(ls: &LoadedScene) -> Result<Coupler, StageError> {
        let c = &ls.scene.couple;
        let mut cfg = CouplingConfig::from_names(&c.void_fraction, &c.drag, "secant", c.alpha_min)
            .map_err(|e| StageError::bad_input(format!("{}: [couple]: {e}", ls.path.display())))?;
        cfg.fluid = FluidProps {
            rho: ls.scene.air.density_kg_m3,
            mu: ls.scene.air.viscosity_pa_s,
        };
        cfg.gravity = [0.0, -ls.scene.air.gravity_m_s2];
        cfg.coarse_grain = ls.scene.dem.coarse_grain_factor;
        Ok(Coupler::new(cfg))
    }

    /// The scene's dispersion model: None for "none", a fresh walk keyed from the scene seed.
    pub(super) fn random_walk(ls: &LoadedScene) -> Result<Option<RandomWalk>, StageError> {
        let model = DispersionModel::from_name(&ls.scene.couple.dispersion).map_err(|e| {
            StageError::bad_input(format!("{}: [couple] dispersion: {e}", ls.path.display()))
        })?;
        Ok(match model {
            DispersionModel::None => None,
            DispersionModel::Drw(p) => Some(RandomWalk::new(
                p,
                ls.scene.particles.seed ^ DISPERSION_SEED_SALT,
            )),
        })
    }

    pub(super) fn inflow_params(ls: &LoadedScene) -> InflowParams {
        let s = &ls.scene;
        let d = dem_setup::diameters(s);
        let (box_min, box_max) = s.inflow_box();
        InflowParams {
            // Parcels of l d, each for l^3 grains (dem::coarse_grain).
            rate_per_s: dem_setup::coarse_grain(s).parcels_for(s.couple.inflow_rate_per_s),
            box_min,
            box_max,
            d_mean_m: d.mean_m,
            d_std_m: d.std_m,
            d_trunc_sigma: s.particles.truncation_sigma,
            velocity: [0.0; 3],
            y_period_m: Some(s.geometry.span_m),
            seed: s.particles.seed,
            stream: 7,
            max_attempts: 1000,
        }
    }

    /// The scene's DEM world without particles and its step, with the coupled run's blow-up
    /// limits.
    fn empty_world(
        ls: &LoadedScene,
        grid: &Grid,
        opt: &CoupleOptions,
    ) -> Result<(World, TimeStep), StageError> {
        let table = dem_setup::material_table(&ls.scene)?;
        let dt = dem_setup::time_step(ls, &table, opt.dt_fraction, opt.allow_unstable)?;
        let blowup = dem_setup::coupled_blowup_limits(
            &ls.scene,
            &table.materials[PARTICLE_MATERIAL as usize],
            &dt,
        );
        let mut world = dem_setup::empty_world(ls, grid, table, &dt)?;
        world.config.blowup = blowup;
        Ok((world, dt))
    }

    /// The run from its state (fresh or restored); the scene gives the solver, the coupler and
    /// the sub-step count, and the work buffers start empty.
    fn assemble(
        ls: &LoadedScene,
        grid: &Grid,
        (world, flow, dt): (World, FlowState, TimeStep),
        clock: Clock,
        series: TimeSeries,
        (initial, removed_before): (u64, u64),
        (dispersion, inflow): (Option<RandomWalk>, Option<Inflow>),
    ) -> Result<Self, StageError> {
        Ok(CoupledRun {
            clock,
            series,
            timings: Timings::default(),
            solver: solver(ls, grid)?,
            coupler: Self::coupler(ls)?,
            dispersion,
            inflow,
            inserted: Inserted::default(),
            grid: grid.clone(),
            roof: Roof::of(ls),
            n_sub: ls.scene.couple.dem_steps_per_cfd_step,
            initial,
            removed_before,
            world,
            flow,
            dt,
            x: vec![],
            z: vec![],
            r: vec![],
            v: [vec![], vec![], vec![]],
            occupied: vec![],
            turb: Default::default(),
            balance_contacts: ContactFinder::default(),
        })
    }

    /// A fresh run from the settled bed and the no-snow air; `flow0` is called only once the
    /// bed has been read and checked, so that a wrong bed is refused before minutes of air.
    pub fn start(
        ls: &LoadedScene,
        grid: &Grid,
        bed: &Path,
        flow0: impl FnOnce() -> Result<FlowState, StageError>,
        opt: &CoupleOptions,
    ) -> Result<Self, StageError> {
        let (mut world, dt) = Self::empty_world(ls, grid, opt)?;
        crate::stages::preflight::bed(ls, &mut world, bed)?;
        let flow0 = flow0()?;
        let mode = ls.scene.couple.input_mode;
        let inflow = if mode == 1 {
            None
        } else {
            Some(Inflow::new(Self::inflow_params(ls)).map_err(|e| {
                StageError::bad_input(format!("{}: inflow: {e}", ls.path.display()))
            })?)
        };
        let initial = world.particles.len() as u64;
        let removed_before = world.removed;
        let dispersion = Self::random_walk(ls)?;
        let clock = Clock {
            step: 0,
            time_s: 0.0,
            dt_s: dt.dt_s,
            coupling_counter: 0,
        };
        let counts = (initial, removed_before);
        let models = (dispersion, inflow);
        let mut run = Self::assemble(
            ls,
            grid,
            (world, flow0, dt),
            clock,
            columns(),
            counts,
            models,
        )?;
        run.flow.time = 0.0;
        run.flow.steps = 0;
        run.record(0.0, 0.0, 0.0);
        Ok(run)
    }

    /// Continue from a restart checkpoint written by `write`.
    pub fn resume(
        ls: &LoadedScene,
        grid: &Grid,
        path: &Path,
        opt: &CoupleOptions,
    ) -> Result<Self, StageError> {
        let r = CheckpointReader::open(path, &[Stage::Couple])?;
        r.require_keys(ls, Scope::Run)?;
        let (mut world, dt) = Self::empty_world(ls, grid, opt)?;
        let clock: Clock = r.restore()?;
        dem_setup::same_step(path, clock.dt_s, &dt)?;
        world
            .import_state(&restore_dem(&r)?)
            .map_err(|e| StageError::bad_input(format!("{}: {e}", path.display())))?;
        let flow: FlowState = r.restore()?;
        // A run from before a column existed continues with it, blank for the earlier rows.
        let series: TimeSeries = r.restore::<TimeSeries>()?.conform_to(&columns());
        let g = r.group("coupling")?;
        let inflow = if ls.scene.couple.input_mode == 1 {
            None
        } else {
            let ig = r.group("rng/inflow")?;
            let st = (|| -> hdf5::Result<InflowState> {
                let seed_bytes = read_u8(&ig, "seed_u64_le")?;
                let seed = u64::from_le_bytes(
                    seed_bytes
                        .as_slice()
                        .try_into()
                        .map_err(|_| hdf5::Error::from("seed must be 8 bytes"))?,
                );
                Ok(InflowState {
                    seed,
                    stream: read_attr_u64(&ig, "stream")?,
                    word_pos: ((read_attr_u64(&ig, "word_pos_hi")? as u128) << 64)
                        | read_attr_u64(&ig, "word_pos_lo")? as u128,
                    carry: read_attr_f64(&ig, "carry")?,
                    inserted_total: read_attr_u64(&ig, "inserted_total")?,
                    deferred: read_attr_u64(&ig, "deferred")?,
                })
            })()
            .map_err(|e| r.missing("/rng/inflow", e))?;
            Some(
                Inflow::restore(Self::inflow_params(ls), st)
                    .map_err(|e| StageError::bad_input(format!("{}: {e}", path.display())))?,
            )
        };
        let dispersion = match Self::random_walk(ls)? {
            None => None,
            Some(fresh) => Some(RandomWalk::restore(fresh.params, restore_dispersion(&r)?)),
        };
        let initial = read_attr_u64(&g, "initial_particles")
            .map_err(|e| r.missing("/coupling/initial_particles", e))?;
        let removed_before = read_attr_u64(&g, "removed_before")
            .map_err(|e| r.missing("/coupling/removed_before", e))?;
        let counts = (initial, removed_before);
        Self::assemble(
            ls,
            grid,
            (world, flow, dt),
            clock,
            series,
            counts,
            (dispersion, inflow),
        )
    }

    /// Write the full state (stage couple) or a snapshot (stage snapshot: the same groups).
    pub fn write(
        &mut self,
        path: &Path,
        ls: &LoadedScene,
        stage: Stage,
        parent: Option<&Path>,
    ) -> Result<PathBuf, StageError> {
        let t = Instant::now();
        let mut prov = Provenance::from_scene(ls);
        if let Some(p) = parent {
            prov = prov.with_parent(p);
        }
        let w = CheckpointWriter::create(path, stage, &prov)?;
        w.save(&self.grid)?;
        w.save(&self.clock)?;
        save_dem(&w, &self.world.export_state())?;
        w.save(&self.flow)?;
        w.save(&self.series)?;
        let g = w.group("coupling")?;
        if let Some(drw) = &self.dispersion {
            save_dispersion(&w, &drw.export())?;
        }
        (|| -> hdf5::Result<()> {
            write_attr_u64(&g, "initial_particles", self.initial)?;
            write_attr_u64(&g, "removed_before", self.removed_before)?;
            write_attr_u64(&g, "dem_steps_per_cfd_step", self.n_sub as u64)?;
            write_attr_f64(&g, "dt_cfd_s", self.dt_cfd())?;
            write_attr_f64(&g, "dt_fraction", self.dt.fraction)?;
            if let Some(inflow) = &self.inflow {
                let s = inflow.export();
                let ig = w.root().group("rng")?.create_group("inflow")?;
                write_u8(
                    &ig,
                    "seed_u64_le",
                    &s.seed.to_le_bytes(),
                    "ChaCha8 seed_from_u64 seed, little endian",
                )?;
                write_attr_u64(&ig, "stream", s.stream)?;
                write_attr_u64(&ig, "word_pos_hi", (s.word_pos >> 64) as u64)?;
                write_attr_u64(&ig, "word_pos_lo", s.word_pos as u64)?;
                write_attr_f64(&ig, "carry", s.carry)?;
                write_attr_u64(&ig, "inserted_total", s.inserted_total)?;
                write_attr_u64(&ig, "deferred", s.deferred)?;
            }
            Ok(())
        })()
        .map_err(|e| w.err(e))?;
        if stage == Stage::Snapshot {
            let p = &self.world.particles;
            let view = ParticleView {
                pos: &p.pos,
                vel: &p.vel,
                radius: &p.radius,
            };
            save_view(&w, &self.grid, &self.flow, &view)?;
        }
        let out = w.commit()?;
        if stage == Stage::Snapshot {
            write_snapshot_xdmf(
                &out,
                &self.grid,
                self.world.particles.len(),
                self.clock.time_s,
            )
            .and_then(|_| {
                let dir = out.parent().unwrap_or(Path::new("."));
                crate::checkpoint::write_series_xdmf(dir, SNAP)
            })
            .map_err(|e| StageError {
                code: 1,
                message: format!("{}: {e}", out.display()),
            })?;
        } else {
            write_field_xdmf(&out, &self.grid)?;
        }
        self.timings.io_s += t.elapsed().as_secs_f64();
        Ok(out)
    }
}
