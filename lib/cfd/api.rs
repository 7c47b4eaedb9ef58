//! Convenience entry points for the stepped-roof scene (Table 2 boundary conditions).

use super::bc::BoundaryConditions;
use super::error::CfdError;
use super::inlet::AtmosphericInlet;
use super::solver::{CfdSolver, Fluid, Settings, SteadyReport, StepReport};
use super::state::{FlowState, MomentumSource};
use super::turbulence::Turbulence;
use crate::mesh::Grid;

/// A solver for the atmospheric scene: Table 2 inlet (west), outflow (east), ground wall
/// (south), symmetry top (north), buildings from the grid's solid mask.
pub fn atmospheric_solver(
    grid: &Grid,
    inlet: &AtmosphericInlet,
    turbulence: &str,
    fluid: Fluid,
    settings: Settings,
) -> Result<CfdSolver, CfdError> {
    let model = Turbulence::from_name(turbulence).map_err(|e| CfdError::Setup(e.to_string()))?;
    let bc = BoundaryConditions::atmospheric(grid, inlet);
    CfdSolver::new(grid.clone(), bc, fluid, model, settings)
}

/// The converged no-snow flow (the precursor of the coupled run).
pub fn solve_steady(
    grid: &Grid,
    inlet: &AtmosphericInlet,
    turbulence: &str,
) -> Result<FlowState, CfdError> {
    solve_steady_with(
        grid,
        inlet,
        turbulence,
        Fluid::default(),
        Settings::default(),
    )
    .map(|r| r.0)
}

/// As `solve_steady`, with the fluid and settings given, also returning the residual history.
/// Not converging within `settings.max_iter` is an error.
pub fn solve_steady_with(
    grid: &Grid,
    inlet: &AtmosphericInlet,
    turbulence: &str,
    fluid: Fluid,
    settings: Settings,
) -> Result<(FlowState, SteadyReport), CfdError> {
    let mut solver = atmospheric_solver(grid, inlet, turbulence, fluid, settings)?;
    let mut state = solver.initial_state();
    let rep = solver.solve_steady(&mut state)?;
    if !rep.converged {
        let r = rep.history.last().copied().unwrap_or_default();
        return Err(CfdError::NotConverged {
            iterations: rep.iterations,
            mass: r.mass,
            u: r.u,
            w: r.w,
            tol: solver.settings.tol,
        });
    }
    Ok((state, rep))
}

impl CfdSolver {
    /// One transient step with the given momentum sources (copied into the state).
    pub fn step_with_sources(
        &mut self,
        state: &mut FlowState,
        dt: f64,
        sources: &MomentumSource,
    ) -> Result<StepReport, CfdError> {
        state.source.clone_from(sources);
        self.step(state, dt)
    }
}
