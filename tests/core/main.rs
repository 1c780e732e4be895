//! The core's tests in one binary: the robot, the controllers, the closed loop, scenarios, and
//! the checks over the repository's documentation. One binary links the crate once for all of
//! them. The tabulated disk sums against the exact disk loop (tests/plant_table.rs) are a binary
//! of their own: they switch a process-wide mode that would change the runs of tests beside
//! them.

#[path = "../support"]
mod support {
    pub mod counting_alloc;
    pub mod regenerate;
    pub mod runs;
}

mod closed_loop;
mod controllers;
mod doc_references;
mod dynamics;
mod fault_schedule;
mod integrator;
mod libm_maths;
mod no_alloc;
mod output_limit;
mod scenario;
