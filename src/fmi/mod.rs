//! What the FMI 2.0 and FMI 3.0 adapters share, for Co-Simulation and Model Exchange, written
//! once: the instance (value store, lifecycle, stepping, continuous states and events, sealed
//! state blobs), the state enum, the logger's message building, panic catching and pointer checks at the C boundary ([`ffi`]), the XML writer's
//! pieces, and the model trait with its variable tables. `crate::fmi2` and `crate::fmi3` are
//! thin: their C signatures, their function × state tables and their model-description layout.
//! The models (`crate::models`) know nothing of either standard.

#[cfg(feature = "fault-injection")]
pub mod fault;
pub mod ffi;
pub mod instance;
pub mod logger;
pub mod model;
pub mod reference;
pub mod saved;
pub mod state;
pub mod terminals;
pub mod units;
pub mod variables;
pub mod xml;

use std::ffi::c_int;

/// The statuses both standards return: `fmi2Status` and `fmi3Status` are C enums of `int`
/// size that number OK, Warning, Discard, Error and Fatal alike (0 to 4).
pub type Status = c_int;
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;

/// The interface type an instance was created for: FMI 2.0's `fmuType`, FMI 3.0's instantiate
/// function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    pub fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        }
    }
}

/// The standard an instance was created through. It picks the getter family of each type and
/// is recorded in the instance's state blobs, so a blob of one standard is refused by the other.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

impl Standard {
    pub fn name(self) -> &'static str {
        match self {
            Standard::Fmi2 => "FMI 2.0",
            Standard::Fmi3 => "FMI 3.0",
        }
    }

    /// The snapshot kind of a model's FMU states under this standard: FMI 2.0 keeps the model's
    /// own kind (blobs written before FMI 3.0 existed still load), FMI 3.0 sets bit 8.
    pub fn state_kind(self, model_kind: u16) -> u16 {
        match self {
            Standard::Fmi2 => model_kind,
            Standard::Fmi3 => model_kind | 0x0100,
        }
    }
}
