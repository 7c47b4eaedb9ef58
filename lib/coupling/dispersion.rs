//! Turbulent dispersion of particles by a discrete random walk (Gosman & Ioannides 1983,
//! "Aspects of computer simulation of liquid-fuelled combustors", AIAA J. Energy 7(6), 482-490).
//!
//! Each particle sees a fluctuation u'_j = zeta_j sqrt(2 k / 3) (zeta standard normal, isotropic
//! turbulence), held for an interaction time, the shorter of the eddy lifetime
//! tau_e = 2 T_L, T_L = C_L k / epsilon (C_L = 0.15 for k-epsilon models: ANSYS Fluent Theory
//! Guide, "Stochastic Tracking", where 0.30 is given for the Reynolds-stress model), and, when the
//! caller supplies the slip and the particle relaxation time tau_p, the eddy crossing time
//! t_cross = -tau_p ln(1 - L_e / (tau_p |u - u_p|)), L_e = C_mu^(3/4) k^(3/2) / epsilon (undefined
//! when L_e >= tau_p |u - u_p|: the particle is trapped and the lifetime applies).
//!
//! Grains held in the bed do not feel the walk ([`BedScreening`]): the walk stands for the eddies
//! a grain meets while the air carries it, and the bed's interior is screened from the air's
//! turbulence (see the type for the sources).
//!
//! Random numbers: one ChaCha8 key from `seed`, one stream per particle (its stable id), and the
//! per-particle word position; the state (seed, stream = id, word_pos, fluctuation, time left) is
//! exported and restored exactly, so a resumed run repeats the same draws on any thread count.

use crate::coupling::error::{check_len, CouplingError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

/// Parameters of the random walk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrwParams {
    /// C_L in T_L = C_L k / epsilon (0.15 for k-epsilon, Fluent Theory Guide).
    pub c_l: f64,
    /// tau_e / T_L (2 in Fluent's constant-lifetime option).
    pub lifetime_factor: f64,
    /// C_mu of the eddy length scale L_e (0.09).
    pub c_mu: f64,
    /// Which grains the fluctuation reaches.
    pub screening: BedScreening,
}

/// How much of the walk's fluctuation a grain feels: none while it touches another grain or a
/// wall, and for a free grain a linear ramp in the fluid fraction at the grain from 0 at
/// `alpha_packed` to 1 at `alpha_dilute`.
///
/// Why: Gosman & Ioannides' walk models a particle carried through eddies by the air; a grain
/// held by contacts in a packed bed is not carried by anything, and the air's turbulence does
/// not reach into the bed. Measurements and pore-resolved simulations of turbulent flow over
/// granular beds find the turbulence intensity falling off within about one grain layer below
/// the surface (Voermans, Ghisalberti & Ivey 2017, J. Fluid Mech. 824, doi:10.1017/jfm.2017.345;
/// Karra, Apte, He & Scheibe 2023, J. Fluid Mech., arXiv:2308.08039: the Reynolds stresses and the
/// fluctuating drag on the grains come from the top layer). A RANS k-epsilon model of the air knows nothing of that screening,
/// so k inside the bed cells is the open-air value, and applied there the walk shakes a packed
/// bed apart. Entrainment from the surface stays with the mean-flow drag of the paper's model
/// (Sect. 2.3); once a grain is free of contacts the walk acts on it.
///
/// The contact test alone would leave the bed's rattlers (grains caged by neighbours without
/// touching them, a few per cent of a random packing) fully exposed, so the fluid fraction ramp
/// screens contact-free grains inside dense regions too: `alpha_packed` = 0.45 is 1 - 0.555, the
/// random loose packing of spheres (Onoda & Liniger 1990, Phys. Rev. Lett. 64, 2727), below which
/// a grain is inside a bed; `alpha_dilute` = 0.9 (solid fraction 0.1, where particle collisions
/// rather than the air control the motion; Elghobashi 1994, Appl. Sci. Res. 52, 309, counts
/// suspensions as dense from a solid fraction of 1e-3, but on the coupling grid a single 3 mm
/// grain alone in a 1 cm cell of the 11 mm slab already gives 0.013).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BedScreening {
    pub alpha_packed: f64,
    pub alpha_dilute: f64,
}

impl Default for BedScreening {
    fn default() -> Self {
        BedScreening {
            alpha_packed: 0.45,
            alpha_dilute: 0.9,
        }
    }
}

impl BedScreening {
    /// Exposure in [0, 1] of a grain with fluid fraction `alpha_f` at it and `touching` a grain
    /// or a wall.
    #[inline]
    pub fn exposure(&self, alpha_f: f64, touching: bool) -> f64 {
        if touching {
            return 0.0;
        }
        ((alpha_f - self.alpha_packed) / (self.alpha_dilute - self.alpha_packed)).clamp(0.0, 1.0)
    }
}

impl Default for DrwParams {
    fn default() -> Self {
        DrwParams {
            c_l: 0.15,
            lifetime_factor: 2.0,
            c_mu: 0.09,
            screening: BedScreening::default(),
        }
    }
}

/// The dispersion models, by name.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum DispersionModel {
    #[default]
    None,
    Drw(DrwParams),
}

crate::registry!(DispersionModel, "dispersion model", [
    "none" => DispersionModel::None,
    "drw" => DispersionModel::Drw(DrwParams::default()),
]);

/// The exportable state (what a checkpoint's /rng and /particles groups store).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DrwSnapshot {
    pub seed: u64,
    /// Stream of each particle (its stable id).
    pub stream: Vec<u64>,
    /// ChaCha8 word position of each particle's stream.
    pub word_pos: Vec<u128>,
    /// Current fluctuation [m/s] (x, y, z).
    pub fluct: [Vec<f64>; 3],
    /// Time left in the current eddy \[s\].
    pub time_left: Vec<f64>,
}

/// Discrete-random-walk state of every particle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RandomWalk {
    pub params: DrwParams,
    state: DrwSnapshot,
}

impl RandomWalk {
    pub fn new(params: DrwParams, seed: u64) -> Self {
        RandomWalk {
            params,
            state: DrwSnapshot {
                seed,
                ..Default::default()
            },
        }
    }

    /// Match the particle arrays: particle p has stable id `ids\[p\]`. A particle keeps its eddy
    /// (fluctuation, time left, stream position) when the DEM reorders, removes or appends
    /// particles; a new id starts its stream at word 0 and draws on the next update. Costs O(n)
    /// and allocates only when the ids changed.
    pub fn sync_ids(&mut self, ids: &[u64]) {
        let s = &mut self.state;
        if s.stream.as_slice() == ids {
            return;
        }
        let old: std::collections::HashMap<u64, usize> = s
            .stream
            .iter()
            .enumerate()
            .map(|(p, &id)| (id, p))
            .collect();
        let n = ids.len();
        let mut word_pos = vec![0u128; n];
        let mut time_left = vec![0.0; n];
        let mut fluct = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        for (p, id) in ids.iter().enumerate() {
            if let Some(&q) = old.get(id) {
                word_pos[p] = s.word_pos[q];
                time_left[p] = s.time_left[q];
                for (dst, src) in fluct.iter_mut().zip(&s.fluct) {
                    dst[p] = src[q];
                }
            }
        }
        s.stream = ids.to_vec();
        s.word_pos = word_pos;
        s.time_left = time_left;
        s.fluct = fluct;
    }

    /// The fluctuation arrays (x, y, z) [m/s], to pass to the force evaluation.
    pub fn fluct(&self) -> [&[f64]; 3] {
        [
            &self.state.fluct[0],
            &self.state.fluct[1],
            &self.state.fluct[2],
        ]
    }

    pub fn export(&self) -> DrwSnapshot {
        self.state.clone()
    }

    pub fn restore(params: DrwParams, snap: DrwSnapshot) -> Self {
        RandomWalk {
            params,
            state: snap,
        }
    }

    /// Advance by dt \[s\]. `k`, `eps`: turbulence at each particle [m^2/s^2], [m^2/s^3]; `crossing`:
    /// optional (slip speed [m/s], tau_p \[s\]) per particle for the eddy crossing time.
    pub fn update(
        &mut self,
        dt: f64,
        k: &[f64],
        eps: &[f64],
        crossing: Option<(&[f64], &[f64])>,
    ) -> Result<(), CouplingError> {
        let n = self.state.stream.len();
        let step = "turbulent dispersion";
        check_len(step, "k", k.len(), n)?;
        check_len(step, "epsilon", eps.len(), n)?;
        if let Some((s, t)) = crossing {
            check_len(step, "slip", s.len(), n)?;
            check_len(step, "tau_p", t.len(), n)?;
        }
        let prm = self.params;
        let seed = self.state.seed;
        let st = &mut self.state;
        let [fx, fy, fz] = &mut st.fluct;
        (&st.stream, &mut st.word_pos, &mut st.time_left, fx, fy, fz)
            .into_par_iter()
            .enumerate()
            .for_each(|(p, (&stream, pos, left, fx, fy, fz))| {
                *left -= dt;
                if *left > 0.0 {
                    return;
                }
                let (kp, ep) = (k[p], eps[p]);
                if !(kp > 0.0 && ep > 0.0 && kp.is_finite() && ep.is_finite()) {
                    // no turbulence here: no fluctuation, look again next step
                    *fx = 0.0;
                    *fy = 0.0;
                    *fz = 0.0;
                    *left = 0.0;
                    return;
                }
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(stream);
                rng.set_word_pos(*pos);
                let s = (2.0 * kp / 3.0).sqrt();
                let z: [f64; 3] = [
                    rng.sample(StandardNormal),
                    rng.sample(StandardNormal),
                    rng.sample(StandardNormal),
                ];
                *pos = rng.get_word_pos();
                *fx = z[0] * s;
                *fy = z[1] * s;
                *fz = z[2] * s;
                let mut t_int = prm.lifetime_factor * prm.c_l * kp / ep;
                if let Some((slip, tau)) = crossing {
                    let le = prm.c_mu.powf(0.75) * kp.powf(1.5) / ep;
                    let q = tau[p] * slip[p];
                    if q > le {
                        t_int = t_int.min(-tau[p] * (1.0 - le / q).ln());
                    }
                }
                *left = t_int;
            });
        Ok(())
    }

    /// The fluctuation each grain feels, into `out` (x, y, z) [m/s]: the walk's fluctuation times
    /// the grain's [`BedScreening::exposure`] from the fluid fraction at it, `alpha_f`, and its
    /// contact flag, `touching`. The walk's own state is left as it is, so the draws do not
    /// depend on the screening. Returns how many grains feel some fluctuation.
    pub fn screened_fluct(
        &self,
        alpha_f: &[f64],
        touching: &[bool],
        out: &mut [Vec<f64>; 3],
    ) -> Result<usize, CouplingError> {
        let n = self.state.stream.len();
        let step = "turbulent dispersion (screening)";
        check_len(step, "alpha_f", alpha_f.len(), n)?;
        check_len(step, "touching", touching.len(), n)?;
        let sc = self.params.screening;
        let mut exposed = 0;
        for (c, o) in out.iter_mut().enumerate() {
            o.resize(n, 0.0);
            let f = &self.state.fluct[c];
            for p in 0..n {
                let e = sc.exposure(alpha_f[p], touching[p]);
                o[p] = e * f[p];
                if c == 0 && e > 0.0 {
                    exposed += 1;
                }
            }
        }
        Ok(exposed)
    }

    /// Eddy interaction time T = lifetime_factor C_L k / epsilon \[s\] (no crossing limit).
    pub fn eddy_lifetime(&self, k: f64, eps: f64) -> f64 {
        self.params.lifetime_factor * self.params.c_l * k / eps
    }
}
