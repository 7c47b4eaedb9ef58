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
//! block  B = [[c_n n n^T + c_t P, c_t r N], [c_t r N^T, c_t r^2 P + c_r I]], N = [n]_x,
//! summed over the contacts (`DampingBlock`), where c_r is the rolling law's torque taken as a
//! rotational dashpot (`contact::RollingLaw`). Backward Euler in the particle's own (v, w):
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
/// sum c_t n (the cross block is r [sum c_t n]_x), and the rolling law's rotational dashpots
/// sum c_r (isotropic, added to the rotational block).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DampingBlock {
    pub normal: [f64; 6],
    pub tangential: [f64; 6],
    pub cross: V3,
    pub rolling: f64,
}

impl DampingBlock {
    /// Add one contact: unit normal `n` from the partner to this particle, dashpots `c_n`, `c_t`
    /// [kg/s] (c_t = 0 while the contact slips: its tangential force is the Coulomb cap) and
    /// the rolling torque's rotational dashpot on this particle `c_r` [N m s].
    #[inline(always)]
    pub fn add(&mut self, n: V3, c_n: f64, c_t: f64, c_r: f64) {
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
        self.rolling += c_r;
    }

    /// The block's factor for a particle of mass `m`, inverse inertia `ii` and radius `r` at the
    /// full step `dt` (see [`DampingFactor`]).
    #[inline(always)]
    pub fn factor(&self, m: f64, ii: f64, r: f64, dt: f64) -> DampingFactor {
        let mut a11 = [0.0; 6];
        let mut a22 = [0.0; 6];
        let (d22, rr) = (1.0 / ii, dt * r * r);
        for k in 0..6 {
            let eye = if k < 3 { 1.0 } else { 0.0 };
            a11[k] = m * eye + dt * (self.normal[k] + self.tangential[k]);
            a22[k] = (d22 + dt * self.rolling) * eye + rr * self.tangential[k];
        }
        let c = [
            dt * r * self.cross[0],
            dt * r * self.cross[1],
            dt * r * self.cross[2],
        ];
        let a22_inv = sym_inverse(&a22);
        // Schur complement A11 - A12 A22^-1 A12^T with A12 = [c]x: column by column,
        // [c]x A22^-1 [c]x^T e_k = c x (A22^-1 (e_k x c)).
        let mut schur = a11;
        let cols: [V3; 3] = [
            cross(c, sym_mul(&a22_inv, cross([1.0, 0.0, 0.0], c))),
            cross(c, sym_mul(&a22_inv, cross([0.0, 1.0, 0.0], c))),
            cross(c, sym_mul(&a22_inv, cross([0.0, 0.0, 1.0], c))),
        ];
        for (k, (i, j)) in SYM_INDEX.iter().enumerate() {
            schur[k] -= cols[*j][*i];
        }
        DampingFactor {
            a22_inv,
            schur_inv: sym_inverse(&schur),
            c,
        }
    }
}

/// The implicit block of one particle, factored for its half kicks: with A12 = [c]x (c = dt r
/// sum c_t n), the inverse of the rotational block and of the Schur complement of the
/// translational one, packed symmetric (xx, yy, zz, xy, xz, yz). Solving is then three 3 x 3
/// products and two cross products per half kick; a particle without contacts has the plain
/// inverse mass and inertia.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DampingFactor {
    pub a22_inv: [f64; 6],
    pub schur_inv: [f64; 6],
    pub c: V3,
}

impl DampingFactor {
    /// The factor of a particle without dashpots: the explicit kick, 1/m and 1/I.
    pub fn free(m: f64, ii: f64) -> Self {
        let im = 1.0 / m;
        DampingFactor {
            a22_inv: [ii, ii, ii, 0.0, 0.0, 0.0],
            schur_inv: [im, im, im, 0.0, 0.0, 0.0],
            c: [0.0; 3],
        }
    }

    /// (dv, dw) of a half kick `h` under force `f` (contact, external and gravity) and torque
    /// `t`: the block solve of the module doc.
    #[inline(always)]
    pub fn kick(&self, h: f64, f: V3, t: V3) -> (V3, V3) {
        let b1 = [h * f[0], h * f[1], h * f[2]];
        let b2 = [h * t[0], h * t[1], h * t[2]];
        let y2 = sym_mul(&self.a22_inv, b2);
        let cy = cross(self.c, y2);
        let dv = sym_mul(
            &self.schur_inv,
            [b1[0] - cy[0], b1[1] - cy[1], b1[2] - cy[2]],
        );
        let cx = cross(self.c, dv);
        let dw = sym_mul(&self.a22_inv, [b2[0] + cx[0], b2[1] + cx[1], b2[2] + cx[2]]);
        (dv, dw)
    }
}

/// (row, column) of each packed symmetric entry.
const SYM_INDEX: [(usize, usize); 6] = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];

#[inline(always)]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Packed symmetric 3 x 3 times a vector.
#[inline(always)]
fn sym_mul(a: &[f64; 6], x: V3) -> V3 {
    [
        a[0] * x[0] + a[3] * x[1] + a[4] * x[2],
        a[3] * x[0] + a[1] * x[1] + a[5] * x[2],
        a[4] * x[0] + a[5] * x[1] + a[2] * x[2],
    ]
}

/// Inverse of a packed symmetric positive definite 3 x 3 (adjugate over the determinant).
#[inline(always)]
fn sym_inverse(a: &[f64; 6]) -> [f64; 6] {
    let (xx, yy, zz, xy, xz, yz) = (a[0], a[1], a[2], a[3], a[4], a[5]);
    let c00 = yy * zz - yz * yz;
    let c11 = xx * zz - xz * xz;
    let c22 = xx * yy - xy * xy;
    let c01 = xz * yz - xy * zz;
    let c02 = xy * yz - xz * yy;
    let c12 = xy * xz - xx * yz;
    let inv_det = 1.0 / (xx * c00 + xy * c01 + xz * c02);
    [
        c00 * inv_det,
        c11 * inv_det,
        c22 * inv_det,
        c01 * inv_det,
        c02 * inv_det,
        c12 * inv_det,
    ]
}

/// Solve A x = b for a symmetric positive definite 6 x 6 A (Cholesky; no pivoting is needed).
/// The reference the factored kick is tested against.
#[allow(clippy::needless_range_loop)] // the factor and the triangular solves index by row and column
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
