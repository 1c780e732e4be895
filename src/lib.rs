//! Fault-tolerant prescribed-performance control of a 2-DOF continuum robot, after
//! S. Xu, "Disturbance Observer-Based Adaptive Fault Tolerant Control with Prescribed Performance
//! of a Continuum Robot", Actuators 2024, 13(7), 267.
//!
//! Layers (dependencies point down only):
//! - [`robot`], [`control`], [`sim`]: the pure-Rust plant, controllers and closed-loop runner,
//!   free of FFI.
//! - [`capi`]: the native C API (`crf_*`) over the core.

pub mod capi;
pub mod control;
pub mod params;
pub mod robot;
pub mod sim;
pub mod snapshot;
