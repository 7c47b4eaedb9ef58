//! Eq. (34), v_iC = f(E_pi-C, n_tC), "obtained by numerical simulations". The paper gives no
//! form; we take a power law v = a E^b n^c (E: mean particle kinetic energy, J; n: inflow rate,
//! 1/s; v: inlet reference speed v_b, m/s), fitted by linear least squares on
//! ln v = ln a + b ln E + c ln n. A power law is the form dimensional reasoning suggests for a
//! speed-energy relation (E ~ v^2 for a fixed rate means b ~ 1/2) and it stays positive.

use super::CalibrationError;
use nalgebra::{DMatrix, DVector};

/// One short coupled run of the sweep.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct SweepPoint {
    /// Inlet reference speed v_b, m/s.
    pub inlet_speed_m_s: f64,
    /// Particle inflow rate n_tC, 1/s.
    pub inflow_rate_per_s: f64,
    /// Mean particle kinetic energy over the run's analysis window, J.
    pub mean_ke_j: f64,
    /// Input mode of Fig. 3 (2 bed plus inflow, 3 inflow only; 0 unknown).
    #[serde(default)]
    pub input_mode: u8,
}

/// The fitted v = a E^b n^c with its quality.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct PowerLawFit {
    pub form: String,
    pub a: f64,
    pub b: f64,
    pub c: f64,
    /// Standard errors of ln a, b, c (NaN-free: zero when the fit has no spare degrees of
    /// freedom).
    pub se_ln_a: f64,
    pub se_b: f64,
    pub se_c: f64,
    /// ln v - ln v_fit per point.
    pub residuals_log: Vec<f64>,
    pub rms_residual_log: f64,
    /// Coefficient of determination of ln v.
    pub r2_log: f64,
    /// Coefficient of determination of v itself.
    pub r2_linear: f64,
    pub n_points: usize,
    /// Residual degrees of freedom, n_points - 3.
    #[serde(default)]
    pub dof: usize,
    /// 2-norm condition number of the regressors [ln E, ln n], centred and scaled to unit
    /// length: sqrt((1 + |r|) / (1 - |r|)) for their correlation r; 1 for a balanced factorial
    /// design. Above ILL_CONDITIONED (|r| > 0.98) b and c trade off against each other.
    #[serde(default)]
    pub condition_number: f64,
    /// Why the fit should not be trusted far, in words (empty when none applies).
    #[serde(default)]
    pub warnings: Vec<String>,
    /// Covariance of (ln a, b, c), s^2 (X^T X)^-1: what a compensated speed's band is made of
    /// (zeros when the fit has no spare degrees of freedom, or was written before it was kept).
    #[serde(default)]
    pub covariance: [[f64; 3]; 3],
}

/// Condition number above which b and c count as confounded (|r| > 0.98).
pub const ILL_CONDITIONED: f64 = 10.0;

impl PowerLawFit {
    /// Eq. (34): the compensated inlet speed for a mean particle energy `e_j` at inflow rate
    /// `n_per_s`, m/s.
    pub fn inlet_speed(&self, e_j: f64, n_per_s: f64) -> f64 {
        self.a * e_j.powf(self.b) * n_per_s.powf(self.c)
    }
    /// The fit inverted for the energy: E = (v / (a n^c))^(1/b), J.
    pub fn energy(&self, v_m_s: f64, n_per_s: f64) -> f64 {
        (v_m_s / (self.a * n_per_s.powf(self.c))).powf(1.0 / self.b)
    }
    /// Standard error of the fitted ln v for the linear combination `x` of (ln a, b, c):
    /// sqrt(x^T C x). At a point, x = (1, ln E, ln n); for a speed that keeps the energy of
    /// another point of the same fit, (0, 0, ln(n / n_ref)), as a and b then cancel.
    pub fn ln_speed_se(&self, x: [f64; 3]) -> f64 {
        let mut v = 0.0;
        for (i, xi) in x.iter().enumerate() {
            for (j, xj) in x.iter().enumerate() {
                v += xi * self.covariance[i][j] * xj;
            }
        }
        v.max(0.0).sqrt()
    }
    /// The band v exp(-+ k se) of the fitted speed `v` whose ln has the combination `x`.
    pub fn speed_band(&self, v_m_s: f64, x: [f64; 3], k: f64) -> (f64, f64) {
        let s = k * self.ln_speed_se(x);
        (v_m_s * (-s).exp(), v_m_s * s.exp())
    }
}

/// Least-squares power-law fit (see the module docs). Needs at least three points with
/// positive values that vary in both E and n.
pub fn fit_power_law(points: &[SweepPoint]) -> Result<PowerLawFit, CalibrationError> {
    let n = points.len();
    if n < 3 {
        return Err(CalibrationError::Input(format!(
            "Eq. (34) fit: {n} sweep points; need at least 3 for v = a E^b n^c"
        )));
    }
    for (i, p) in points.iter().enumerate() {
        if !(p.inlet_speed_m_s > 0.0 && p.inflow_rate_per_s > 0.0 && p.mean_ke_j > 0.0) {
            return Err(CalibrationError::Input(format!(
                "Eq. (34) fit: point {i} has v {} m/s, n {} /s, E {} J (all must be > 0)",
                p.inlet_speed_m_s, p.inflow_rate_per_s, p.mean_ke_j
            )));
        }
    }
    let x = DMatrix::from_fn(n, 3, |i, j| match j {
        0 => 1.0,
        1 => points[i].mean_ke_j.ln(),
        _ => points[i].inflow_rate_per_s.ln(),
    });
    let y = DVector::from_fn(n, |i, _| points[i].inlet_speed_m_s.ln());
    let spread = |j: usize| {
        let col = x.column(j);
        col.max() - col.min()
    };
    if spread(1) < 1e-12 {
        return Err(CalibrationError::Input(
            "Eq. (34) fit: all mean kinetic energies are equal; b is not identifiable".into(),
        ));
    }
    if spread(2) < 1e-12 {
        return Err(CalibrationError::Input(
            "Eq. (34) fit: all inflow rates are equal; c is not identifiable (sweep n_tC too)"
                .into(),
        ));
    }
    let xtx = x.transpose() * &x;
    let inv = xtx.clone().try_inverse().ok_or_else(|| {
        CalibrationError::Input(
            "Eq. (34) fit: ln E and ln n are collinear in the sweep; vary them independently"
                .into(),
        )
    })?;
    // Solve by SVD (better conditioned than the normal equations) for the coefficients.
    let beta =
        x.clone().svd(true, true).solve(&y, 1e-12).map_err(|e| {
            CalibrationError::Input(format!("Eq. (34) fit: least squares failed: {e}"))
        })?;
    let fitted = &x * &beta;
    let res: Vec<f64> = (0..n).map(|i| y[i] - fitted[i]).collect();
    let ss_res: f64 = res.iter().map(|r| r * r).sum();
    let ybar = y.mean();
    let ss_tot: f64 = y.iter().map(|v| (v - ybar) * (v - ybar)).sum();
    let v: Vec<f64> = points.iter().map(|p| p.inlet_speed_m_s).collect();
    let vbar = v.iter().sum::<f64>() / n as f64;
    let ss_res_lin: f64 = (0..n)
        .map(|i| (v[i] - fitted[i].exp()).powi(2))
        .sum::<f64>();
    let ss_tot_lin: f64 = v.iter().map(|x| (x - vbar) * (x - vbar)).sum();
    let s2 = if n > 3 { ss_res / (n - 3) as f64 } else { 0.0 };
    let se = |j: usize| (s2 * inv[(j, j)]).max(0.0).sqrt();
    let r2 = |res: f64, tot: f64| if tot > 0.0 { 1.0 - res / tot } else { 1.0 };
    // Centred and unit-length regressors: the intercept's own collinearity with ln E (which
    // sits near -20) says nothing about how well b and c are separated.
    let centred = DMatrix::from_fn(n, 2, |i, j| x[(i, j + 1)] - x.column(j + 1).mean());
    let scaled = DMatrix::from_fn(n, 2, |i, j| centred[(i, j)] / centred.column(j).norm());
    let sv = scaled.singular_values();
    let condition_number = sv.max() / sv.min().max(f64::MIN_POSITIVE);
    let dof = n - 3;
    let (b, c) = (beta[1], beta[2]);
    let r2_log = r2(ss_res, ss_tot);
    let mut warnings = Vec::new();
    if dof == 0 {
        warnings.push(
            "3 points for 3 coefficients: the fit passes through every point, its residuals are \
             zero by construction and its standard errors are undefined (reported as 0)"
                .to_string(),
        );
    } else if dof < 3 {
        warnings.push(format!(
            "only {dof} residual degree(s) of freedom: the standard errors rest on {dof} number(s)"
        ));
    }
    if condition_number > ILL_CONDITIONED {
        warnings.push(format!(
            "ill-conditioned: condition number {condition_number:.1} > {ILL_CONDITIONED} \
             (ln E nearly a linear function of ln n over the sweep); b and c trade off"
        ));
    }
    for (name, v, e) in [("b", b, se(1)), ("c", c, se(2))] {
        if dof > 0 && e > 0.5 * v.abs() {
            warnings.push(format!(
                "{name} = {v:.4} +/- {e:.4}: not determined to better than 50 %"
            ));
        }
    }
    if dof > 0 && r2_log < 0.9 {
        warnings.push(format!(
            "the power law explains only {:.1} % of the variance of ln v",
            100.0 * r2_log.max(0.0)
        ));
    }
    Ok(PowerLawFit {
        form: "v_iC = a * E^b * n_tC^c  (least squares on ln v; E mean particle KE in J, n_tC in 1/s, v in m/s)".into(),
        a: beta[0].exp(),
        b: beta[1],
        c: beta[2],
        se_ln_a: se(0),
        se_b: se(1),
        se_c: se(2),
        rms_residual_log: (ss_res / n as f64).sqrt(),
        residuals_log: res,
        r2_log,
        r2_linear: r2(ss_res_lin, ss_tot_lin),
        n_points: n,
        dof,
        condition_number,
        warnings,
        covariance: std::array::from_fn(|i| std::array::from_fn(|j| s2 * inv[(i, j)])),
    })
}
