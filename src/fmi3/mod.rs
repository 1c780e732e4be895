//! The FMI 3.0 co-simulation adapter (in progress): its platform types.

pub mod types;
