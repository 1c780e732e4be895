//! The C API's tests in one binary: the functions called as C calls them, the examples built
//! and run, and the two generated headers (include/crf.h, include/crf_fmi2.h). One binary links
//! the crate once for all of them.

#[path = "../support"]
mod support {
    pub mod counting_alloc;
    pub mod regenerate;
}

mod capi_campaign;
mod capi_errors;
mod capi_examples;
mod capi_mirrors;
mod capi_no_alloc;
mod capi_scenario;
mod capi_simulate;
mod capi_state;
mod fmi2_header;
mod header;
