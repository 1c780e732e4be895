//! The FMI 2.0 co-simulation adapter, written once for both FMUs (as the Reference FMUs keep one
//! `fmi2Functions.c`): the 34 exports, the state machine, the logger, FMU-state blobs, and the
//! model description writer. It knows the models only through their variable tables and the
//! [`model::Slave`] trait; `crate::fmus` provides those.

pub mod exports;
#[cfg(feature = "fault-injection")]
pub mod fault;
pub mod instance;
pub mod logger;
pub mod model;
pub mod state;
pub mod types;
pub mod units;
pub mod variables;
pub mod xml;
