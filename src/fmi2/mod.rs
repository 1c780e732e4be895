//! The FMI 2.0 co-simulation adapter, written once for both FMUs (as the Reference FMUs keep one
//! `fmi2Functions.c`): the 34 exports, the FMI 2.0 state machine and the model-description
//! layout. What it shares with the FMI 3.0 adapter (instance, logger, FMU-state blobs, model
//! trait, variable tables) lives in `crate::fmi` and is re-exported here under its old paths.

pub mod exports;
pub mod state;
pub mod types;
pub mod xml;

#[cfg(feature = "fault-injection")]
pub use crate::fmi::fault;
pub use crate::fmi::{instance, logger, model, units, variables};
