//! The FMI layers' tests in one binary: both standards' exports, calling sequences, FMU states,
//! threads, the model descriptions and the fuzzers (`fuzz_fmi`). One binary links the crate
//! once for all of them.

#[path = "../support"]
mod support {
    pub mod budget;
    pub mod corpus;
    pub mod counting_alloc;
    pub mod fmi;
    pub mod fmi2_table;
    pub mod fmi3;
    pub mod fmi3_calls;
    pub mod host;
    pub mod regenerate;
}

mod fmi2;
mod fmi2_lazy_outputs;
mod fmi2_me_rhs;
mod fmi2_no_alloc;
mod fmi2_safe_output;
mod fmi2_sequence;
mod fmi2_state_blobs;
mod fmi2_threads;
mod fmi3;
mod fmi3_no_alloc;
mod fmi3_sequence;
mod fuzz_fmi;
mod fuzz_regressions;
mod me_controller;
mod me_no_alloc;
mod model_description;
mod released_vrs;
