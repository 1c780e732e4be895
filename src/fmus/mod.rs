//! The two FMUs, one variable table each, bound to the core: `ContinuumRobot` (the plant) and
//! `AftcController` (the controllers). Both live in the same shared library; `fmi2Instantiate`
//! picks the model by GUID.

pub mod bind;
pub mod controller;
pub mod robot;

use crate::fmi2::model::ModelDescription;

pub static MODELS: [&ModelDescription; 2] = [&robot::DESCRIPTION, &controller::DESCRIPTION];
