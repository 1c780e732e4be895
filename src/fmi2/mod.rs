//! The FMI 2.0 co-simulation adapter, written once for both FMUs (as the Reference FMUs keep one
//! `fmi2Functions.c`): the exports, the FMI 2.0 state machine and the model-description
//! layout. What it shares with the FMI 3.0 adapter (instance, logger, FMU-state blobs, model
//! trait, variable tables) lives in `crate::fmi`.

pub mod exports;
pub mod state;
pub mod types;
pub mod xml;
