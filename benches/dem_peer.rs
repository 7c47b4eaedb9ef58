//! snowdrift's side of the LIGGGHTS comparison (`make bench-dem`, driven by
//! benches/bench_dem.py). Reads the same inputs as benches/peers/liggghts/run.py:
//!
//! ```text
//! dem_peer settle     --particles bed.csv --params params.json --steps MAX --out settled.csv
//! dem_peer throughput --particles bed.csv --params params.json --steps N [--repeats 5]
//! ```
//!
//! `bed.csv`: id,x,y,z,radius [m]; `params.json`: the keys run.py documents. One JSON line on
//! stdout. The model is the LIGGGHTS-equivalent one: Hertz-Mindlin with tangential history, CDT
//! rolling, and (if `cohesion`) linear cohesion with K doubled, because our area is the Hertz
//! disc pi R* delta while LIGGGHTS `sjkr` uses the geometric intersection disc (about 2 pi R*
//! delta for equal spheres). Restitution <= 0.05 is raised to 0.06 as run.py does (LIGGGHTS
//! refuses it), so both engines get the same damping.

use std::time::Instant;

use serde_json::Value;
use snowdrift::dem::walls::{Domain, Wall, WallShape};
use snowdrift::dem::*;

const LIGGGHTS_MIN_RESTITUTION: f64 = 0.06;

fn arg(name: &str) -> Option<String> {
    let a: Vec<String> = std::env::args().collect();
    a.iter()
        .position(|x| x == name)
        .and_then(|k| a.get(k + 1).cloned())
}

fn need(name: &str) -> String {
    arg(name).unwrap_or_else(|| {
        eprintln!("missing {name}");
        std::process::exit(2)
    })
}

/// CPU time of this process, all threads (utime + stime from /proc/self/stat, 100 ticks/s) [s].
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let rest = s.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let t = |k: usize| f.get(k).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (t(11) + t(12)) / 100.0
}

struct Bed {
    id: Vec<u64>,
    pos: Vec<[f64; 3]>,
    radius: Vec<f64>,
}

fn read_csv(path: &str) -> Bed {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let col = |c: &str| {
        head.iter()
            .position(|h| h.trim() == c)
            .unwrap_or_else(|| panic!("{path}: no column {c}"))
    };
    let (ci, cx, cy, cz, cr) = (col("id"), col("x"), col("y"), col("z"), col("radius"));
    let mut b = Bed {
        id: vec![],
        pos: vec![],
        radius: vec![],
    };
    for l in lines.filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = l.split(',').collect();
        let g = |k: usize| -> f64 { f[k].trim().parse().unwrap() };
        b.id.push(g(ci) as u64);
        b.pos.push([g(cx), g(cy), g(cz)]);
        b.radius.push(g(cr));
    }
    b
}

fn num(v: &Value, k: &str) -> f64 {
    v[k].as_f64()
        .unwrap_or_else(|| panic!("params: missing number {k}"))
}

fn interaction(v: &Value, cohesion: bool) -> Interaction {
    let e = num(v, "e");
    Interaction {
        restitution: if e <= 0.05 {
            LIGGGHTS_MIN_RESTITUTION
        } else {
            e
        },
        static_friction: num(v, "mu_s"),
        rolling_friction: num(v, "mu_r"),
        // sjkr's intersection disc is about twice our pi R* delta: double K (see the file doc).
        cohesion_energy_density_j_m3: if cohesion { 2.0 * num(v, "K") } else { 0.0 },
        surface_energy_j_m2: 0.0,
    }
}

/// The world of params.json with the particles of `bed` (ids in file order).
fn build(prm: &Value, bed: &Bed, cohesion: bool) -> World {
    let pm = &prm["particle"];
    let wm = &prm["wall"];
    let mats = MaterialTable::new(
        vec![
            Material {
                name: "snow".into(),
                density_kg_m3: num(pm, "density"),
                youngs_modulus_pa: num(pm, "E"),
                poisson_ratio: num(pm, "nu"),
            },
            Material {
                name: "wall".into(),
                density_kg_m3: 2400.0,
                youngs_modulus_pa: num(wm, "E"),
                poisson_ratio: num(wm, "nu"),
            },
        ],
        &[
            (0, 0, interaction(&prm["pp"], cohesion)),
            (0, 1, interaction(&prm["pw"], cohesion)),
            (1, 1, interaction(&prm["pw"], cohesion)),
        ],
    )
    .unwrap();
    let d = prm["domain"].as_array().unwrap();
    let d: Vec<f64> = d.iter().map(|x| x.as_f64().unwrap()).collect();
    let mut walls = vec![Wall {
        shape: WallShape::PlaneZ {
            z_m: num(prm, "ground_z"),
        },
        material: 1,
    }];
    for b in prm["boxes"].as_array().unwrap() {
        let b: Vec<f64> = b
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        walls.push(Wall {
            shape: WallShape::BoxXZ {
                x0: b[0],
                x1: b[1],
                z0: b[2],
                z1: b[3],
            },
            material: 1,
        });
    }
    // The loose lattice falls freely at first: the growth monitor is for coupled runs.
    let blowup = BlowupLimits {
        ke_window_steps: 0,
        ..Default::default()
    };
    let cfg = DemConfig {
        dt_s: num(prm, "dt_s"),
        gravity_m_s2: [0.0, 0.0, -num(prm, "gravity")],
        domain: Domain {
            x_min: d[0],
            x_max: d[1],
            z_min: d[2],
            z_max: d[3],
            span_m: num(prm, "span_m"),
        },
        skin_m: std::env::var("DEM_SKIN_M")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.3e-3),
        skin_horizon_steps: 0,
        partial_rebuild_share: 0.0,
        contact: ContactModelSpec::from_names(
            "hertz_mindlin",
            if cohesion { "linear_area" } else { "none" },
            "cdt",
            false,
        )
        .unwrap(),
        blowup,
        // The point-implicit damping of the stages' default; DEM_IMPLICIT_DAMPING=0 measures
        // the explicit dashpots at the same step.
        implicit_damping: std::env::var("DEM_IMPLICIT_DAMPING").map_or(true, |v| v != "0"),
    };
    let mut w = World::new(cfg, mats, walls, DemRng::new(1, 0)).unwrap();
    for i in 0..bed.id.len() {
        w.add_particle(bed.pos[i], bed.radius[i], 0).unwrap();
    }
    w
}

/// (x0, x1, z_base) of the support face: bedstats.py rule 1.
fn support(prm: &Value, bed: &Bed) -> (f64, f64, f64) {
    let mut xs: Vec<f64> = bed.pos.iter().map(|p| p[0]).collect();
    xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = xs.len();
    let xm = if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    };
    let mut best: Option<(f64, f64, f64)> = None;
    for b in prm["boxes"].as_array().unwrap() {
        let b: Vec<f64> = b
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        if b[0] <= xm && xm <= b[1] && best.is_none_or(|s| b[3] > s.2) {
            best = Some((b[0], b[1], b[3]));
        }
    }
    best.unwrap_or((f64::NEG_INFINITY, f64::INFINITY, num(prm, "ground_z")))
}

/// Mean kinetic energy (translation + rotation) per bed particle [J], run.py's criterion.
fn bed_ke(w: &World, s: (f64, f64, f64)) -> f64 {
    let p = &w.particles;
    let (mut ke, mut n) = (0.0, 0usize);
    for i in 0..p.len() {
        let x = p.pos[i];
        if x[0] >= s.0 && x[0] <= s.1 && x[2] > s.2 {
            let v = p.vel[i];
            let o = p.omega[i];
            ke += 0.5 * p.mass[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
                + 0.5 * (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]) / p.inv_inertia[i];
            n += 1;
        }
    }
    ke / (n as f64 + 1e-300)
}

fn settle_mode(prm: &Value, bed: &Bed) {
    let max_steps: u64 = need("--steps").parse().unwrap();
    let out = need("--out");
    let thr = prm["settle_ke_per_particle_J"].as_f64().unwrap_or(2.0e-13);
    let every = prm["settle_check_every"].as_u64().unwrap_or(2000);
    let sup = support(prm, bed);
    let mut w = build(prm, bed, prm["cohesion"].as_bool().unwrap_or(false));
    let t0 = Instant::now();
    let c0 = cpu_seconds();
    let mut ke = f64::INFINITY;
    while w.step < max_steps {
        w.run(every).unwrap();
        ke = bed_ke(&w, sup);
        if ke < thr {
            break;
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - c0;
    let p = &w.particles;
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by_key(|&i| p.id[i]);
    let mut s = String::from("id,x,y,z,radius,vx,vy,vz\n");
    for &i in &order {
        let (x, v) = (p.pos[i], p.vel[i]);
        // The input's ids, so both engines' settled files name the same grains.
        s += &format!(
            "{},{:.9e},{:.9e},{:.9e},{:.9e},{:.6e},{:.6e},{:.6e}\n",
            bed.id[p.id[i] as usize], x[0], x[1], x[2], p.radius[i], v[0], v[1], v[2]
        );
    }
    std::fs::write(&out, s).unwrap();
    println!(
        "{}",
        serde_json::json!({
            "peer": "snowdrift", "mode": "settle", "n_particles": bed.id.len(),
            "n_particles_end": p.len(), "steps": w.step, "settled": ke < thr,
            "ke_mean_bed_end_J": ke, "settle_time_s": w.time_s, "wall_s": wall, "cpu_s": cpu,
            "threads": rayon::current_num_threads(), "settled_csv": out,
        })
    );
}

fn throughput_mode(prm: &Value, bed: &Bed) {
    let steps: u64 = need("--steps").parse().unwrap();
    let repeats: usize = arg("--repeats").and_then(|s| s.parse().ok()).unwrap_or(5);
    let mut w = build(prm, bed, prm["cohesion"].as_bool().unwrap_or(false));
    w.prepare().unwrap();
    let (mut wall, mut cpu, mut ps) = (vec![], vec![], vec![]);
    for _ in 0..repeats {
        let n0 = w.particles.len() as f64;
        let t = Instant::now();
        let c = cpu_seconds();
        w.run(steps).unwrap();
        wall.push(t.elapsed().as_secs_f64());
        cpu.push(cpu_seconds() - c);
        ps.push(steps as f64 * 0.5 * (n0 + w.particles.len() as f64));
    }
    let rate: Vec<f64> = (0..repeats).map(|k| ps[k] / wall[k]).collect();
    let rate_cpu: Vec<f64> = (0..repeats).map(|k| ps[k] / cpu[k]).collect();
    let med = |v: &[f64]| {
        let mut v = v.to_vec();
        v.sort_by(|a, b| a.partial_cmp(b).unwrap());
        v[v.len() / 2]
    };
    let t = w.timings;
    let tot = t.kicks_s + t.neighbours_s + t.forces_s;
    println!(
        "{}",
        serde_json::json!({
            "peer": "snowdrift", "mode": "throughput", "n_particles": bed.id.len(),
            "n_particles_end": w.particles.len(), "steps": steps, "repeats": repeats,
            "threads": rayon::current_num_threads(),
            "particle_steps_per_s": med(&rate), "runs_particle_steps_per_s": rate,
            "particle_steps_per_cpu_s": med(&rate_cpu), "wall_s": wall, "cpu_s": cpu,
            "pairs": w.n_pairs(), "rebuilds": w.neighbour_rebuilds(),
            "contacts": w.contact_counts().0,
            "phase_share": {"kicks": t.kicks_s / tot, "neighbours": t.neighbours_s / tot,
                            "forces": t.forces_s / tot},
        })
    );
}

fn main() {
    let mode = std::env::args()
        .skip(1)
        .find(|a| a == "settle" || a == "throughput")
        .unwrap_or_else(|| {
            eprintln!("usage: dem_peer settle|throughput --particles CSV --params JSON ...");
            std::process::exit(2)
        });
    let prm: Value =
        serde_json::from_str(&std::fs::read_to_string(need("--params")).unwrap()).unwrap();
    let bed = read_csv(&need("--particles"));
    if mode == "settle" {
        settle_mode(&prm, &bed);
    } else {
        throughput_mode(&prm, &bed);
    }
}
