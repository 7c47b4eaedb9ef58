//! DEM benchmarks (not run by `make test`).
//!
//! `cargo bench --bench dem_throughput -- throughput [N]`: particle-steps per second of a settled
//! cohesive bed of N grains (default 20,000) on the current rayon pool (RAYON_NUM_THREADS).
//! `cargo bench --bench dem_throughput -- replay SCENE MESH CKPT CFD_STEPS`: resumes a coupled
//! run from its checkpoint and times CFD_STEPS coupled steps, with the DEM's phase times, its
//! listed pairs and contacts per grain and its rebuilds: the cost of a real drifting bed.
//! `cargo bench --bench dem_throughput -- stability`: settles a cohesive bed of 400 grains at a
//! range of dt / T_R and prints the r.m.s. speed afterwards, to measure the critical step that
//! `snowdrift::dem::stability` is calibrated against.

use std::time::Instant;

use snowdrift::dem::contact::ContactModelSpec;
use snowdrift::dem::settle::{bed_diagnostics, boxed_bed};
use snowdrift::dem::stability::{analyse, StabilityParams};
use snowdrift::dem::{DiameterDistribution, Interaction, Material};

fn stability() {
    let d = DiameterDistribution::zhao2016();
    let p = StabilityParams::for_bed(
        Material::snow_zhao2016(),
        Interaction::snow_snow_zhao2016(),
        0.5 * d.min_m(),
        true,
        0.02,
    );
    let p = StabilityParams {
        implicit_damping: std::env::var("DEM_IMPLICIT_DAMPING").is_ok_and(|v| v == "1"),
        ..p
    };
    let a = analyse(&StabilityParams {
        mode_factor: 1.0,
        ..p.clone()
    });
    println!("pair analysis: {a:#?}");
    println!(
        "bed analysis (mode factor {}): {:#?}",
        p.mode_factor,
        analyse(&p)
    );
    let fracs: Vec<f64> = std::env::args()
        .skip_while(|a| a != "stability")
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let fracs = if fracs.is_empty() {
        vec![0.05, 0.075, 0.1, 0.15, 0.2, 0.3, 0.5]
    } else {
        fracs
    };
    for &f in &fracs {
        let mut w = boxed_bed(400, 0.03, 0.011, f, ContactModelSpec::default(), 3).unwrap();
        w.config.blowup.ke_window_steps = 0;
        w.config.blowup.max_overlap_ratio = 0.5;
        w.config.implicit_damping = std::env::var("DEM_IMPLICIT_DAMPING").is_ok_and(|v| v == "1");
        let t_end: f64 = std::env::var("DEM_T_END")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.3);
        let mut line = format!("dt/T_R = {f:.3}:");
        let mut err = None;
        let mut next = 0.05;
        while w.time_s < t_end {
            if let Err(e) = w.step() {
                err = Some(e);
                break;
            }
            if w.time_s >= next {
                let b = bed_diagnostics(&w, 0.0, 0.03, 0.0);
                line += &format!(" t={:.2} rms={:.2e}", w.time_s, b.rms_speed_m_s);
                next += 0.05;
            }
        }
        let b = bed_diagnostics(&w, 0.0, 0.03, 0.0);
        println!(
            "{line} | removed {} z {:.2} surface {:.4} m {}",
            w.removed,
            b.coordination,
            b.surface_mean_m,
            err.map(|e| e.to_string()).unwrap_or_default()
        );
    }
}

/// CPU time of this process (all threads) [s], from /proc/self/stat (utime + stime), so that
/// a figure on a shared machine can be read per core-second as well as per wall-second.
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let rest = s.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |k: usize| f.get(k).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    // Fields after the command name: state is 0, utime is 11, stime is 12; 100 ticks/s.
    (ticks(11) + ticks(12)) / 100.0
}

fn throughput() {
    let n: usize = std::env::args()
        .skip_while(|a| a != "throughput")
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000);
    // A strip 3.3 mm per 1.2 grains deep... keep the aspect of Case 1: depth about 0.1 m.
    let width = n as f64 * 14.2e-9 / (0.6 * 0.011 * 0.1);
    let frac: f64 = std::env::var("DEM_DT_FRACTION")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.1);
    let mut spec = ContactModelSpec::default();
    if std::env::var("DEM_NO_COHESION").is_ok() {
        spec.cohesion = snowdrift::dem::CohesionKind::None;
    }
    let mut w = boxed_bed(n, width, 0.011, frac, spec, 5).unwrap();
    w.config.implicit_damping = std::env::var("DEM_IMPLICIT_DAMPING").map_or(true, |v| v != "0");
    let t0 = Instant::now();
    let n_settle: u64 = std::env::var("DEM_SETTLE_STEPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000);
    w.run(n_settle).unwrap();
    let b = bed_diagnostics(&w, 0.0, width, 0.0);
    println!(
        "settling {n_settle} steps: {:.1} s; {b:?}",
        t0.elapsed().as_secs_f64()
    );
    w.timings = Default::default();
    let mut times = Vec::new();
    let mut cpu = Vec::new();
    for _ in 0..5 {
        let t = Instant::now();
        let c = cpu_seconds();
        w.run(200).unwrap();
        times.push(t.elapsed().as_secs_f64());
        cpu.push(cpu_seconds() - c);
    }
    cpu.sort_by(|a, b| a.partial_cmp(b).unwrap());
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let med = times[2];
    println!(
        "N = {n}, threads = {}: median {:.3} s per 200 steps = {:.3e} particle-steps/s wall, {:.3e} per CPU-second (rebuilds so far {}, pairs {})",
        rayon::current_num_threads(),
        med,
        200.0 * n as f64 / med,
        200.0 * n as f64 / cpu[2],
        w.neighbour_rebuilds(),
        w.n_pairs()
    );
    println!("phase times over 1000 steps: {:?}", w.timings);
}

/// Cost of one contact evaluation in isolation (no memory traffic).
fn kernel() {
    use snowdrift::dem::contact::{
        CdtRolling, ContactInput, ContactLaw, HertzMindlin, LinearCohesion,
    };
    use snowdrift::dem::MaterialTable;
    let mats = MaterialTable::zhao2016();
    let pp = *mats.pair(0, 0);
    let law = HertzMindlin {
        cohesion: LinearCohesion::default(),
        rolling: CdtRolling,
        clip_attractive: false,
        friction_normal_force: Default::default(),
    };
    let mut h = snowdrift::dem::contact::ContactHistory {
        tangential: [1e-7, 0.0, 0.0],
        rolling: [0.0; 3],
    };
    let mut acc = 0.0;
    let n = 20_000_000u64;
    let t = Instant::now();
    for k in 0..n {
        let e = (k % 1000) as f64 * 1e-9;
        let c = ContactInput {
            n: [0.6, 0.0, 0.8],
            delta: 2e-5 + e,
            v_rel: [1e-4, 2e-5, -1e-4 + e],
            w_rel: [0.1, 0.2, 0.0],
            r_i: 1.5e-3,
            r_j: 1.5e-3,
            r_star: 0.75e-3,
            m_star: 2.1e-7,
            inv_inertia_i: 2.6e12,
            inv_inertia_j: 2.6e12,
            dt: 5e-6,
        };
        let o = law.evaluate(&c, &pp, &mut h);
        acc += o.force_i[2];
    }
    let el = t.elapsed().as_secs_f64();
    println!(
        "contact kernel: {:.1} ns per evaluation ({acc:.3e})",
        el / n as f64 * 1e9
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "replay") {
        replay(&args);
    } else if args.iter().any(|a| a == "kernel") {
        kernel();
    } else if args.iter().any(|a| a == "stability") {
        stability();
    } else {
        throughput();
    }
}

/// Time a few coupled steps resumed from a real checkpoint (nothing is written).
fn replay(args: &[String]) {
    use snowdrift::checkpoint::{CheckpointReader, Stage};
    use snowdrift::mesh::Grid;
    use snowdrift::scene::Scene;
    use snowdrift::stages::couple::{CoupleOptions, CoupledRun};
    let a: Vec<&String> = args.iter().skip_while(|a| *a != "replay").skip(1).collect();
    if a.len() < 4 {
        eprintln!("replay SCENE MESH CKPT CFD_STEPS");
        std::process::exit(2);
    }
    let ls = Scene::load(a[0]).unwrap();
    let grid: Grid = CheckpointReader::open(a[1], &[Stage::Mesh])
        .unwrap()
        .restore()
        .unwrap();
    let steps: u64 = a[3].parse().unwrap();
    let opt = CoupleOptions {
        output_dir: std::env::temp_dir(),
        until_s: None,
        resume: None,
        dt_fraction: None,
        allow_unstable: false,
        quiet: true,
        max_cfd_steps_now: None,
    };
    let mut run = CoupledRun::resume(&ls, &grid, std::path::Path::new(a[2]), &opt).unwrap();
    // DEM_SKIN_HORIZON: another skin horizon for the same state (a cost setting, lib/dem).
    if let Some(h) = std::env::var("DEM_SKIN_HORIZON")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        run.world.config.skin_horizon_steps = h;
    }
    // DEM_PARTIAL_SHARE: another share for partial list rebuilds (a cost setting, 0: all full).
    if let Some(x) = std::env::var("DEM_PARTIAL_SHARE")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        run.world.config.partial_rebuild_share = x;
    }
    let n = run.world.particles.len();
    let p0 = run.world.partial_neighbour_rebuilds();
    let (t0, c0, r0) = (
        Instant::now(),
        cpu_seconds(),
        run.world.neighbour_rebuilds(),
    );
    run.world.timings = Default::default();
    for _ in 0..steps {
        run.advance().unwrap();
    }
    let (wall, cpu) = (t0.elapsed().as_secs_f64(), cpu_seconds() - c0);
    let (pp, pw) = run.world.contact_counts();
    let dem_steps = steps * ls.scene.couple.dem_steps_per_cfd_step as u64;
    println!(
        "{n} grains, {steps} CFD steps ({dem_steps} DEM steps) on {} threads: {wall:.2} s wall, {cpu:.2} s CPU; DEM {:.2} s = {:.2} ms per DEM step; rebuilds {} ({} partial); pairs listed {:.2} per grain, touching {:.2} per grain (+ {pw} wall contacts)",
        rayon::current_num_threads(),
        run.timings.dem_s,
        run.timings.dem_s / dem_steps as f64 * 1e3,
        run.world.neighbour_rebuilds() - r0,
        run.world.partial_neighbour_rebuilds() - p0,
        run.world.n_pairs() as f64 / n as f64,
        pp as f64 / n as f64,
    );
    println!("DEM phase times: {:?}", run.world.timings);
}
