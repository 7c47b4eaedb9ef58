//! Convection schemes. Implicit first-order upwind plus an explicit (deferred) correction to
//! the high-order face value (Khosla & Rubin 1974), so the matrix stays an M-matrix while the
//! converged solution carries the bounded second-order TVD face value.

/// Face-value scheme for convection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convection {
    /// First-order upwind.
    Upwind,
    /// TVD with the van Leer (1974) limiter psi(r) = (r + |r|) / (1 + |r|).
    VanLeer,
}

impl Convection {
    pub fn from_name(name: &str) -> Result<Self, String> {
        match name {
            "upwind" => Ok(Convection::Upwind),
            "van_leer" => Ok(Convection::VanLeer),
            o => Err(format!(
                "unknown convection scheme '{o}'; valid: upwind, van_leer"
            )),
        }
    }

    /// The correction on the face at `xf` between adjacent nodes `c` (upwind) and `d` of a line
    /// of `n` nodes, with `at(m)` node m's (value, position); the far-upwind node is the next one
    /// beyond `c` away from `d`, when the line has it.
    #[inline]
    pub fn correction_on_line(
        self,
        c: usize,
        d: usize,
        n: usize,
        xf: f64,
        at: impl Fn(usize) -> (f64, f64),
    ) -> f64 {
        let far = if d > c {
            c.checked_sub(1)
        } else {
            (c + 1 < n).then_some(c + 1)
        };
        let ((phi_c, xc), (phi_d, xd)) = (at(c), at(d));
        self.correction(far.map(&at), phi_c, xc, phi_d, xd, xf)
    }

    /// phi_f(TVD) - phi_C for the face at `xf` between the upwind node C (`xc`) and the downwind
    /// node D (`xd`), with the far-upwind node U (`up`, if it exists). On a non-uniform grid
    /// r is the ratio of the upwind to the downwind gradient and psi scales the linear
    /// interpolation C -> D, so psi = 1 is central differencing.
    #[inline]
    pub fn correction(
        self,
        up: Option<(f64, f64)>,
        phi_c: f64,
        xc: f64,
        phi_d: f64,
        xd: f64,
        xf: f64,
    ) -> f64 {
        match self {
            Convection::Upwind => 0.0,
            Convection::VanLeer => {
                let Some((phi_u, xu)) = up else { return 0.0 };
                let dd = (phi_d - phi_c) / (xd - xc);
                if dd.abs() < 1e-300 {
                    return 0.0;
                }
                let r = ((phi_c - phi_u) / (xc - xu)) / dd;
                let psi = (r + r.abs()) / (1.0 + r.abs());
                // psi <= 2 bounds the face value by phi_C and phi_D on a uniform grid (face
                // half-way); on a graded one the face can sit beyond half-way, so the weight
                // psi (xf - xc)/(xd - xc) is capped at 1 (face value never beyond phi_D).
                let w = (psi * (xf - xc) / (xd - xc)).min(1.0);
                w * dd * (xd - xc)
            }
        }
    }
}
