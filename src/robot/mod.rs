//! The continuum robot: kinematics, Lagrange dynamics, and the true plant with friction,
//! disturbance and actuator faults. Pure Rust; knows nothing of controllers or FMI.

pub mod backbone;
pub mod disturbance;
pub mod dynamics;
pub mod faults;
pub mod friction;
pub mod integrator;
mod lanes;
pub mod params;
pub mod plant;
mod poly;
pub mod shape;
pub mod table;

pub use dynamics::{Dynamics, Terms};
pub use params::RobotParams;
pub use plant::{MAX_SUBSTEPS, Plant, PlantOutputs, PlantParams, StepTooLong};
