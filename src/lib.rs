//! Fault-tolerant prescribed-performance control of a 2-DOF continuum robot, after
//! S. Xu, "Disturbance Observer-Based Adaptive Fault Tolerant Control with Prescribed Performance
//! of a Continuum Robot", Actuators 2024, 13(7), 267.
//!
//! Layers (dependencies point down only):
//! - [`robot`], [`control`], [`sim`]: the pure-Rust plant, controllers and closed-loop runner,
//!   free of FFI.
//! - [`fmi`]: what both FMI adapters share; [`fmi2`], [`fmi3`]: the FMI 2.0 and
//!   FMI 3.0 co-simulation adapters, thin over it; [`models`]: the two
//!   models' variable tables, bound to the core.
//! - [`capi`]: the native C API (`crf_*`) over the core.
//!
//! [`enumeration`] declares every enumeration of the interface once, for all the layers.
//!
//! Without the default feature `std` (and with `libm`) the crate is `#![no_std]` and heap-free:
//! [`robot`], [`control`] and the controller part of [`capi`], for microcontrollers
//! (docs/embedded.md).

#![cfg_attr(not(feature = "std"), no_std)]

pub mod capi;
pub mod control;
pub mod enumeration;
#[cfg(feature = "std")]
pub mod fmi;
#[cfg(feature = "std")]
pub mod fmi2;
#[cfg(feature = "std")]
pub mod fmi3;
#[cfg(not(feature = "std"))]
mod math;
#[cfg(feature = "std")]
pub mod models;
#[cfg(feature = "std")]
mod panic;
pub mod params;
pub mod robot;
#[cfg(feature = "std")]
pub mod sim;
#[cfg(feature = "std")]
pub mod snapshot;
pub mod text;
pub mod trig;
