//! `make pareto` (issue 8): a one-at-a-time sweep of the knobs that trade cost for accuracy on a
//! small Case 1 scene — coarse graining, CFD cell size, DEM dt over the Rayleigh step, coupling
//! interval, pressure-solver tolerance, void-fraction kernel — each point a chain of file targets
//! (so an interrupted sweep resumes), then wall time against the depth-profile error of each
//! point with respect to the finest run, and the Pareto front.

pub mod accuracy;
pub mod chart;
pub mod compare;
pub mod front;
pub mod output;
pub mod plan;
pub mod realisations;
pub mod timing;

pub use accuracy::{Accuracy, Profile};
pub use front::pareto_front;
pub use plan::{ParetoPlan, PlanError, PointSpec};
