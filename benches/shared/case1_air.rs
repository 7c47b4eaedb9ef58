//! The Case 1 air on a refined mesh, shared by the cost benches (`scaling`, `air_scaling_diag`),
//! so that both time the same solver on the same grid.

use snowdrift::cfd::{atmospheric_solver, CfdSolver, FlowState, Settings};
use snowdrift::mesh::Grid;
use snowdrift::scene::Scene;
use snowdrift::stages::couple::{fluid, inlet};
use std::path::Path;

/// The realizable k-epsilon air of the Case 1 scene after its first transient step.
pub struct RefinedAir {
    pub grid: Grid,
    pub solver: CfdSolver,
    pub state: FlowState,
    /// The coupled run's CFD step (50 DEM steps of 4.5e-6 s), divided by `refine` to keep the
    /// Courant number [s].
    pub dt_s: f64,
}

/// Every cell size of the Case 1 mesh divided by `refine`.
pub fn refined_case1_air(refine: f64) -> RefinedAir {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/tsuchiya2002.toml");
    let mut ls = Scene::load(&path).expect("the Case 1 scene");
    let m = &mut ls.scene.mesh;
    m.min_cell_m /= refine;
    m.max_cell_m /= refine;
    m.roof_max_cell_m /= refine;
    let grid = snowdrift::mesh::build_stepped_roof(&ls.scene);
    let mut solver = atmospheric_solver(
        &grid,
        &inlet(&ls),
        "realizable_ke",
        fluid(&ls),
        Settings::default(),
    )
    .expect("the Case 1 air");
    let mut state = solver.initial_state();
    let dt_s = 2.25e-4 / refine;
    solver.step(&mut state, dt_s).expect("first step");
    RefinedAir {
        grid,
        solver,
        state,
        dt_s,
    }
}
