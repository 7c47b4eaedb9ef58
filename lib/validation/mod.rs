//! Validation of a finished run against what the paper reports (issue 6, docs/design.md §4 rung 4): the
//! criteria file, the verdicts, the report, and the verification ladder the tests record.

pub mod criteria;
pub mod judge;
pub mod ladder;
pub mod paper;
pub mod paper_compensation;
pub mod paper_record;
pub mod realisations;
pub mod report;

pub use criteria::{Criteria, Judgement};
pub use judge::{judge, Evidence, Status, Verdict};
