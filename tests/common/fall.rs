//! A snow grain falling in still air: the paper's drag (Eqs. 6-8) written out independently of
//! the library, its terminal velocity as a root, and the fall integrated through the library's
//! coupling chain (void fraction -> interpolation -> forces), for the terminal-velocity tests.

use snowdrift::coupling::{Coupler, CouplingConfig, DragModel, FluidProps, ParticleState};
use snowdrift::mesh::Grid;
use std::f64::consts::PI;

/// Air density [kg/m^3] and viscosity [Pa s], Table 2.
pub const RHO_F: f64 = 1.225;
pub const MU_F: f64 = 1.79e-5;
/// Snow grain density [kg/m^3] and diameter [m], Table 1.
pub const RHO_P: f64 = 30.0;
pub const D: f64 = 3.0e-3;
pub const G: f64 = 9.81;

/// Eq. (8).
pub fn cd(re: f64) -> f64 {
    if re <= 0.5 {
        24.0 / re
    } else if re <= 1000.0 {
        24.0 * (1.0 + 0.15 * re.powf(0.687)) / re
    } else {
        0.44
    }
}

/// |F_drag| on a grain of diameter `d` [m] falling at `v` [m/s] in still air, alpha_F = 1 (Eqs. 6-7).
pub fn drag(d: f64, v: f64) -> f64 {
    0.5 * cd(RHO_F * d * v / MU_F) * RHO_F * PI * d * d / 4.0 * v * v
}

/// Terminal velocity of a grain of diameter `d` [m]: the root of m g (1 - rho_F/rho_p) = F_drag(v)
/// by bisection [m/s].
pub fn terminal_root(d: f64) -> f64 {
    let weight = RHO_P * PI * d.powi(3) / 6.0 * G * (1.0 - RHO_F / RHO_P);
    let (mut lo, mut hi) = (1e-6, 10.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if drag(d, mid) > weight {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Speed after 3 s of fall from rest in still air (RK4, 1 ms steps) of a parcel of `l` grains'
/// diameter and l^3 grains' mass, through the coupling with the `zhao2016` drag, on a 10 x 40
/// column of 1 m x 40 m and spanwise depth `span_m` [m/s].
pub fn coupled_fall_speed(l: f64, span_m: f64) -> f64 {
    let grid = Grid::uniform(10, 40, 1.0, 40.0, span_m);
    let cfg = CouplingConfig {
        drag: DragModel::from_name("zhao2016").unwrap(),
        gravity: [0.0, -G],
        coarse_grain: l,
        fluid: FluidProps {
            rho: RHO_F,
            mu: MU_F,
        },
        ..Default::default()
    };
    let mut c = Coupler::new(cfg);
    let u = vec![0.0; 11 * 40];
    let w = vec![0.0; 10 * 41];
    // still air: p' = p - rho g.r is uniform (gravity lives in the pressure)
    c.update_pressure_gradient(&grid, &vec![0.0; 400]).unwrap();
    let r = 0.5 * l * D;
    let m = RHO_P * PI / 6.0 * (l * D).powi(3);
    let accel = |z: f64, vz: f64| -> f64 {
        let (x, rad) = ([0.5], [r]);
        c.update_void_fraction(&grid, &x, &[z], &rad).unwrap();
        let st = ParticleState {
            x: &x,
            z: &[z],
            radius: &rad,
            v: [&[0.0], &[0.0], &[vz]],
        };
        c.particle_forces(&grid, &u, &w, &st, None).unwrap();
        c.forces.total(0)[1] / m - G
    };
    super::rk4_fall_speed(accel, 38.0, 1.0e-3, 3000)
}
