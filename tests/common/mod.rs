//! Grid builders shared by the air-solver tests: geometric grading between given faces and the
//! stepped roof of docs/design.md §3 built from them (independent of the mesh stage, so the solver tests
//! do not move when the production mesh generator changes).
#![allow(dead_code)]

pub mod dem_scene;
pub mod fall;
pub mod stages;
pub mod thrown_bed;

use snowdrift::mesh::Grid;

/// A rayon pool of `n` threads, for runs compared across thread counts.
pub fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
}

/// `n` cells over [a, b], geometric, first cell `h0` at a (or at b if `from_end`).
pub fn graded(a: f64, b: f64, n: usize, h0: f64, from_end: bool) -> Vec<f64> {
    let len = b - a;
    let total = |r: f64| {
        if (r - 1.0).abs() < 1e-12 {
            h0 * n as f64
        } else {
            h0 * (r.powi(n as i32) - 1.0) / (r - 1.0)
        }
    };
    let (mut lo, mut hi) = (0.5, 3.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if total(mid) > len {
            hi = mid
        } else {
            lo = mid
        }
    }
    let r = 0.5 * (lo + hi);
    let mut h: Vec<f64> = (0..n).map(|i| h0 * r.powi(i as i32)).collect();
    let s: f64 = h.iter().sum();
    h.iter_mut().for_each(|v| *v *= len / s);
    if from_end {
        h.reverse();
    }
    let mut f = vec![a];
    for v in h {
        f.push(f.last().unwrap() + v);
    }
    f
}

pub fn both(a: f64, b: f64, n: usize, h0: f64) -> Vec<f64> {
    let m = 0.5 * (a + b);
    let mut f = graded(a, m, n / 2, h0, false);
    f.extend_from_slice(&graded(m, b, n - n / 2, h0, true)[1..]);
    f
}

pub fn join(parts: &[Vec<f64>]) -> Vec<f64> {
    let mut out = parts[0].clone();
    for p in &parts[1..] {
        out.extend_from_slice(&p[1..]);
    }
    out
}

/// The stepped roof (docs/design.md §3): lower roof 0.9 m high, 2.7 m long, windward wall at x = 8 m;
/// higher roof 1.8 m high, 1.8 m long; domain 31 m x 10 m; min cell `h0` at the walls.
pub fn stepped_roof(scale: f64, h0: f64) -> Grid {
    let n = |c: f64| ((c * scale).round() as usize).max(4);
    let xf = join(&[
        graded(0.0, 8.0, n(30.0), h0, true),
        both(8.0, 10.7, n(30.0), h0),
        both(10.7, 12.5, n(24.0), h0),
        graded(12.5, 31.0, n(40.0), h0, false),
    ]);
    let zf = join(&[
        both(0.0, 0.9, n(20.0), h0),
        both(0.9, 1.8, n(20.0), h0),
        graded(1.8, 10.0, n(30.0), h0, false),
    ]);
    let mut g = Grid::new(xf, zf, 0.011);
    g.mark_solid_box(8.0, 10.7, 0.0, 0.9);
    g.mark_solid_box(10.7, 12.5, 0.0, 1.8);
    g
}

/// Speed of a grain falling from rest after `steps` classical RK4 steps of `dt_s` on (z, v_z),
/// with the acceleration `accel(z, v_z)` [m/s^2]; the terminal-velocity tests compare it with the
/// root of Eq. (8). Returns the downward speed [m/s].
pub fn rk4_fall_speed(
    mut accel: impl FnMut(f64, f64) -> f64,
    z0: f64,
    dt: f64,
    steps: usize,
) -> f64 {
    let (mut z, mut v) = (z0, 0.0);
    for _ in 0..steps {
        let (k1z, k1v) = (v, accel(z, v));
        let (k2z, k2v) = (
            v + 0.5 * dt * k1v,
            accel(z + 0.5 * dt * k1z, v + 0.5 * dt * k1v),
        );
        let (k3z, k3v) = (
            v + 0.5 * dt * k2v,
            accel(z + 0.5 * dt * k2z, v + 0.5 * dt * k2v),
        );
        let (k4z, k4v) = (v + dt * k3v, accel(z + dt * k3z, v + dt * k3v));
        z += dt / 6.0 * (k1z + 2.0 * k2z + 2.0 * k3z + k4z);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    -v
}

/// A DEM configuration for a few grains in free space: no gravity, a 2 m box around the origin,
/// the paper's 11 mm slab, a fixed 0.3 mm skin.
pub fn free_dem(
    dt_s: f64,
    contact: snowdrift::dem::ContactModelSpec,
    blowup: snowdrift::dem::BlowupLimits,
    implicit_damping: bool,
) -> snowdrift::dem::DemConfig {
    snowdrift::dem::DemConfig {
        dt_s,
        gravity_m_s2: [0.0; 3],
        domain: snowdrift::dem::Domain {
            x_min: -1.0,
            x_max: 1.0,
            z_min: -1.0,
            z_max: 1.0,
            span_m: 0.011,
        },
        skin_m: 3e-4,
        skin_horizon_steps: 0,
        partial_rebuild_share: 0.0,
        contact,
        blowup,
        implicit_damping,
    }
}
