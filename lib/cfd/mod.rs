//! The air phase (Sect. 2.1, Eqs. 1-4; docs/design.md §3 "Air"): 2D incompressible RANS, finite volume on
//! the non-uniform tensor grid `crate::mesh::Grid`, staggered (MAC) velocities.
//!
//! Layout (see `state`): `u[i + (nx+1)*k]` on x-faces, `w[i + nx*k]` on z-faces (k in 0..=nz),
//! cell-centred `p` [Pa], `k`, `eps`, `nu_t`, `alpha_f`, `alpha_f_old` at `i + nx*k`.
//!
//! Discretisation and choices:
//! - alpha_F multiplies the time, convection and pressure-gradient terms (Eq. (3)); the viscous
//!   stress is not weighted (as printed in Eq. (3)); continuity d(aF)/dt + div(aF u) = 0 (Eq. (1)
//!   with no phase change). Face alpha_F = mean of the fluid cells either side.
//! - Convection: implicit upwind + deferred correction to TVD van Leer (bounded, second order)
//!   for momentum, k and epsilon (`Settings::turbulence_convection`); for k and epsilon the
//!   correction is switched on after a first-order start-up and a net negative correction is
//!   made implicit, so they stay positive by construction (`keps`).
//! - Steady: SIMPLEC (default) or SIMPLE with under-relaxation; converged when the scaled mass,
//!   momentum, k and epsilon residuals are all below `Settings::tol`.
//! - Transient: backward Euler, implicit momentum solved by alternating line Gauss-Seidel to
//!   1e-6 reduction (stable at any CFL), then an incremental pressure correction with SIMPLEC
//!   d-coefficients (one outer iteration = incremental projection; `outer_per_step` > 1 gives
//!   PIMPLE-style iterations), turbulence once per step.
//! - Pressure: symmetric variable-coefficient equation, MG-preconditioned CG with Galerkin 2x2
//!   aggregation and a line smoother (`pressure`); a pure-Neumann problem is pinned at one cell.
//! - Turbulence: `Turbulence::from_name` ("realizable_ke", "standard_ke", "kato_launder", "k_omega_sst",
//!   "laminar"); log-law wall functions on every wall (`turbulence::wall`).
//! - Momentum source (coupling, Eq. (5)): `FlowState::source`, force per unit cell volume
//!   e - beta*u [N/m^3] on each velocity face; beta is implicit.
//! - Gravity is absorbed into the pressure (docs/design.md §3); the -2/3 k part of the Reynolds stress too.

pub mod api;
pub mod bc;
pub mod convection;
pub mod error;
pub mod inlet;
mod keps;
pub mod linear;
mod momentum;
mod pcorr;
pub mod pressure;
pub mod roof_flow;
pub mod roof_peer;
pub mod roof_report;
pub mod solver;
mod sst;
pub mod state;
pub mod steady_monitor;
pub mod turbulence;

pub use api::{atmospheric_solver, solve_steady, solve_steady_with};
pub use bc::{BoundaryConditions, InletProfile, SideBc};
pub use convection::Convection;
pub use error::CfdError;
pub use inlet::AtmosphericInlet;
pub use solver::{CfdSolver, Coupling, Fluid, Residuals, Settings, SteadyReport, StepReport};
pub use state::{FlowState, MomentumSource};
pub use turbulence::{Laminar, Turbulence, TurbulenceModulation};
