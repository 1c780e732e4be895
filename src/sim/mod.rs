//! Closed-loop simulation: scenario files, the native runner, summaries and CSV output.

pub mod campaign;
pub mod csv;
pub mod pages;
pub mod runner;
pub mod scenario;
pub mod summary;

pub use runner::{Row, run};
pub use scenario::{Scenario, ScenarioError};
pub use summary::{Results, Summary};
