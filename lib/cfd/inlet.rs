//! The atmospheric inlet of Table 2 (Sect. 3.4): power-law wind, turbulence intensity by height,
//! k and epsilon from them.

/// Parameters of the Table 2 inlet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtmosphericInlet {
    /// Reference speed v_b [m/s] at height z_b.
    pub v_b: f64,
    /// Reference height z_b [m] (not stated in the paper; 10 m is the meteorological
    /// convention, docs/design.md §3).
    pub z_b: f64,
    /// Power-law exponent alpha (0.16 after Davenport 1965).
    pub alpha: f64,
    /// C_mu used in the inlet epsilon (Table 2: 0.09).
    pub c_mu: f64,
}

impl Default for AtmosphericInlet {
    fn default() -> Self {
        AtmosphericInlet {
            v_b: 24.0,
            z_b: 10.0,
            alpha: 0.16,
            c_mu: 0.09,
        }
    }
}

impl AtmosphericInlet {
    /// u = v_b (z/z_b)^alpha [m/s] (Table 2).
    pub fn u(&self, z_m: f64) -> f64 {
        self.v_b * (z_m.max(0.0) / self.z_b).powf(self.alpha)
    }
    /// I_u = 0.23 for z < 5 m, 0.1 (z/350)^-0.21 for 5 <= z <= 350 m (Table 2); held at its
    /// 350 m value above.
    pub fn intensity(&self, z_m: f64) -> f64 {
        if z_m < 5.0 {
            0.23
        } else {
            0.1 * (z_m.min(350.0) / 350.0).powf(-0.21)
        }
    }
    /// k = 1.5 (u I_u)^2 [m^2/s^2] (Table 2).
    pub fn k(&self, z_m: f64) -> f64 {
        1.5 * (self.u(z_m) * self.intensity(z_m)).powi(2)
    }
    /// Turbulence length scale L = 100 (z/30)^0.5 [m] (Table 2).
    pub fn length_scale(&self, z_m: f64) -> f64 {
        100.0 * (z_m.max(0.0) / 30.0).sqrt()
    }
    /// epsilon = C_mu^(3/4) k^(3/2) / L [m^2/s^3] (Table 2).
    pub fn eps(&self, z_m: f64) -> f64 {
        let l = self.length_scale(z_m).max(1e-6);
        self.c_mu.powf(0.75) * self.k(z_m).powf(1.5) / l
    }
}
