//! Exact and quadrature volumes of a sphere clipped to slabs and boxes, so that particle volume
//! is shared between bins without a bias from centre binning (bins of a few diameters).

use std::f64::consts::PI;

/// Volume of a sphere of radius `r` lying at `x' <= t` (x' measured from the centre), exact:
/// V(t) = pi (r^2 t - t^3/3) + 2 pi r^3/3 for -r <= t <= r.
pub fn sphere_volume_below(r: f64, t: f64) -> f64 {
    let t = t.clamp(-r, r);
    PI * (r * r * t - t * t * t / 3.0) + 2.0 * PI * r * r * r / 3.0
}

/// Volume of a sphere (centre `xc`, radius `r`) inside the slab a <= x <= b, exact.
pub fn sphere_volume_in_slab(xc: f64, r: f64, a: f64, b: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    (sphere_volume_below(r, b - xc) - sphere_volume_below(r, a - xc)).max(0.0)
}

/// Area of a disc of radius `rho` (centre at 0) lying at z' <= t, exact:
/// A(t) = rho^2 acos(-t/rho) + t sqrt(rho^2 - t^2).
fn disc_area_below(rho: f64, t: f64) -> f64 {
    if rho <= 0.0 {
        return 0.0;
    }
    let t = t.clamp(-rho, rho);
    rho * rho * (-t / rho).clamp(-1.0, 1.0).acos() + t * (rho * rho - t * t).max(0.0).sqrt()
}

/// 16-point Gauss-Legendre nodes and weights on [-1, 1] (positive half; symmetric).
const GL16: [(f64, f64); 8] = [
    (0.0950125098376374, 0.1894506104550685),
    (0.2816035507792589, 0.1826034150449236),
    (0.4580167776572274, 0.1691565193950025),
    (0.6178762444026438, 0.1495959888165767),
    (0.755_404_408_355_003, 0.1246289712555339),
    (0.8656312023878318, 0.0951585116824928),
    (0.9445750230732326, 0.0622535239386479),
    (0.9894009349916499, 0.0271524594117541),
];

/// Volume of a sphere (centre (xc, zc), radius r, unbounded in y) inside the box
/// [ax, bx] x [az, bz]: the x-integral of the disc-band area, by 16-point Gauss-Legendre on the
/// substitution x = r sin(theta) (removes the square-root end behaviour), on pieces split where
/// the cross-section disc starts to cross a z plane (kinks of the integrand). Relative error
/// below 1e-6 for any cut (tests/profile_depth.rs).
pub fn sphere_volume_in_box(xc: f64, zc: f64, r: f64, ax: f64, bx: f64, az: f64, bz: f64) -> f64 {
    let lo = ((ax - xc) / r).clamp(-1.0, 1.0).asin();
    let hi = ((bx - xc) / r).clamp(-1.0, 1.0).asin();
    if hi <= lo || bz <= az {
        return 0.0;
    }
    let f = |theta: f64| {
        let x = r * theta.sin();
        let rho = (r * r - x * x).max(0.0).sqrt();
        let band = disc_area_below(rho, bz - zc) - disc_area_below(rho, az - zc);
        band * r * theta.cos()
    };
    let mut cuts = [lo, hi, lo, lo, lo, lo];
    let mut nc = 2;
    for t in [bz - zc, az - zc] {
        if t.abs() < r {
            let th = ((r * r - t * t).sqrt() / r).asin();
            for c in [-th, th] {
                if c > lo && c < hi {
                    cuts[nc] = c;
                    nc += 1;
                }
            }
        }
    }
    let cuts = &mut cuts[..nc];
    cuts.sort_by(|a, b| a.total_cmp(b));
    let mut total = 0.0;
    for w in cuts.windows(2) {
        let (mid, half) = (0.5 * (w[1] + w[0]), 0.5 * (w[1] - w[0]));
        let mut sum = 0.0;
        for &(node, wt) in &GL16 {
            sum += wt * (f(mid - half * node) + f(mid + half * node));
        }
        total += sum * half;
    }
    total.max(0.0)
}

/// Volume of a sphere of radius r.
pub fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * PI * r * r * r
}
