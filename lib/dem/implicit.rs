//! Point-implicit damping: each particle's own velocity and spin in its contacts' dashpots are
//! taken at the end of the step, its partners' at the start (a block-Jacobi step, no system
//! solved across particles).
//!
//! Why: with the paper's e = 0.01 the dashpots are overdamped (damping ratio 0.75 normal, 1.4
//! for the tangential mode coupled to rotation) and, explicit as in LIGGGHTS, they set the
//! stable step (w^2 h^2 + 2 g h < 4: 0.116 T_R for the cohesive bed), not the contact stiffness
//! (w h < 2). Taken implicitly they leave the limit: an isolated contact is stable for w h < 2
//! whatever its damping.
//!
//! Formula. A contact with unit normal n (from the partner to this particle) and dashpots c_n,
//! c_t damps this particle's normal velocity and the tangential slip of its contact point,
//! v_c = P (v + r n x w), P = I - n n^T. Over the particle's (v, w) its dashpots are the 6 x 6
//! block  B = [[c_n n n^T + c_t P, c_t r N], [c_t r N^T, c_t r^2 P]], N = [n]_x, summed over
//! the contacts (`DampingBlock`). Backward Euler in the particle's own (v, w):
//!   (diag(m, m, m, I, I, I) + dt B) (dv, dw) = h (F + F_ext + m g, T)
//! for a half kick of h = dt/2 with the contact force F evaluated with all dashpots at the
//! half-step velocities. At rest (F + m g = 0) nothing changes; rolling without slip (v_c
//! unchanged) is not resisted; only what a dashpot resists is slowed by it.
//!
//! Reference: the block-Jacobi (locally implicit) treatment of viscous contact damping, e.g.
//! Moreau-Jean and the "implicit damping" of Samiei et al. (2013); the pair-wise stability
//! analysis is `dem::stability`. Restrictions: the coupling between particles stays explicit,
//! so a bed mode whose neighbours move against each other is stable only for B dt / m bounded
//! by the backward-Euler Jacobi iteration (|eigenvalues| <= 1); measured with `make stability`.

use super::vec3::V3;

/// The sum of a particle's contact dashpots: the three independent parts of the block B (module
/// doc): sum c_n n n^T and sum c_t P as packed symmetric 3 x 3 (xx, yy, zz, xy, xz, yz), and
/// sum c_t n (the cross block is r [sum c_t n]_x).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DampingBlock {
    pub normal: [f64; 6],
    pub tangential: [f64; 6],
    pub cross: V3,
}

impl DampingBlock {
    /// Add one contact: unit normal `n` from the partner to this particle, dashpots `c_n`, `c_t`
    /// [kg/s] (c_t = 0 while the contact slips: its tangential force is the Coulomb cap).
    #[inline(always)]
    pub fn add(&mut self, n: V3, c_n: f64, c_t: f64) {
        let nn = [
            n[0] * n[0],
            n[1] * n[1],
            n[2] * n[2],
            n[0] * n[1],
            n[0] * n[2],
            n[1] * n[2],
        ];
        for (k, &q) in nn.iter().enumerate() {
            self.normal[k] += c_n * q;
            let eye = if k < 3 { 1.0 } else { 0.0 };
            self.tangential[k] += c_t * (eye - q);
        }
        for (s, &q) in self.cross.iter_mut().zip(&n) {
            *s += c_t * q;
        }
    }

    /// (dv, dw) of a half kick `h` with the full step `dt` in the implicit block, for a
    /// particle of mass `m`, inverse inertia `ii` and radius `r` under force `f` (contact,
    /// external and gravity) and torque `t`.
    #[allow(clippy::too_many_arguments)] // the particle's four scalars and the kick's three
    #[inline(always)]
    pub fn kick(&self, m: f64, ii: f64, r: f64, dt: f64, h: f64, f: V3, t: V3) -> (V3, V3) {
        let inertia = 1.0 / ii;
        let sym = |p: &[f64; 6], s: f64, d: f64| -> [[f64; 3]; 3] {
            [
                [d + s * p[0], s * p[3], s * p[4]],
                [s * p[3], d + s * p[1], s * p[5]],
                [s * p[4], s * p[5], d + s * p[2]],
            ]
        };
        let mut vv = sym(&self.tangential, dt, m);
        let nn = sym(&self.normal, dt, 0.0);
        for a in 0..3 {
            for b in 0..3 {
                vv[a][b] += nn[a][b];
            }
        }
        let ww = sym(&self.tangential, dt * r * r, inertia);
        // dt r [s]_x: the cross block (v rows, w columns); its transpose below the diagonal.
        let s = [
            dt * r * self.cross[0],
            dt * r * self.cross[1],
            dt * r * self.cross[2],
        ];
        let vw = [[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]];
        let mut a = [[0.0; 6]; 6];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] = vv[i][j];
                a[i + 3][j + 3] = ww[i][j];
                a[i][j + 3] = vw[i][j];
                a[j + 3][i] = vw[i][j];
            }
        }
        let x = solve_spd6(
            &a,
            [h * f[0], h * f[1], h * f[2], h * t[0], h * t[1], h * t[2]],
        );
        ([x[0], x[1], x[2]], [x[3], x[4], x[5]])
    }
}

/// Solve A x = b for a symmetric positive definite 6 x 6 A (Cholesky; no pivoting is needed).
#[inline(always)]
pub fn solve_spd6(a: &[[f64; 6]; 6], b: [f64; 6]) -> [f64; 6] {
    let mut l = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            let mut s = a[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            l[i][j] = if i == j { s.sqrt() } else { s / l[j][j] };
        }
    }
    let mut y = [0.0; 6];
    for i in 0..6 {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = [0.0; 6];
    for i in (0..6).rev() {
        let mut s = y[i];
        for k in i + 1..6 {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    x
}
