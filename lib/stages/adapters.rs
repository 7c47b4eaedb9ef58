//! Scene-to-physics adapters shared by the stages: the physics modules' own parameter types
//! filled from a scene's tables, in one place, so that no stage reaches into another for them.

use crate::cfd::{AtmosphericInlet, Fluid};
use crate::scene::LoadedScene;

/// The inlet profile of Table 2 from `[inlet]`.
pub fn inlet(ls: &LoadedScene) -> AtmosphericInlet {
    let i = &ls.scene.inlet;
    AtmosphericInlet {
        v_b: i.reference_speed_m_s,
        z_b: i.reference_height_m,
        alpha: i.power_law_exponent,
        ..Default::default()
    }
}

/// Air density and kinematic viscosity from `[air]`.
pub fn fluid(ls: &LoadedScene) -> Fluid {
    let a = &ls.scene.air;
    Fluid {
        rho: a.density_kg_m3,
        nu: a.viscosity_pa_s / a.density_kg_m3,
    }
}
