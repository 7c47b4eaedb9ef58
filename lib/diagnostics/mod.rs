//! Run diagnostics: time series written to checkpoints and CSV, stability monitors, and the
//! cost log of the coupled stage.

pub mod cost;
mod series;

pub use series::{window_mean, window_std, TimeSeries};
