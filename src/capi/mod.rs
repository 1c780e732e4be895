//! Native C API (`crf_*`) over the pure core; `include/crf.h` is generated from this module by
//! cbindgen (`CRF_REGENERATE=1 cargo test -p crf --test capi header::`).
//!
//! Conventions shared by every function:
//! - Every fallible call returns a [`CrfStatus`]; `CRF_OK` (0) is success, every error is negative.
//! - On error, output arguments are left untouched and a message is recorded twice: in the
//!   handle (`crf_controller_last_error`, `crf_plant_last_error`), when there is a valid one, and
//!   in the calling thread (`crf_last_error`), always. Successful calls do not clear either.
//! - NULL or misaligned pointers, handles of the wrong kind, NaN/Inf inputs and non-positive steps
//!   are rejected with a code, never dereferenced; no panic crosses the boundary (a caught panic
//!   returns `CRF_ERR_PANIC` and poisons the handle until it is reset or a state is restored).
//! - Threads: a handle may move between threads but must be used by one thread at a time; distinct
//!   handles share no mutable state, so different threads may drive different handles at once.
//! - Real time: sample, advance, step and the getters allocate nothing and take no lock, also on
//!   their error paths (messages go to fixed buffers); create, free and the state functions
//!   allocate.
//!
//! The parameter structs are written out field by field, not generated from the core's, because
//! cbindgen reads the source without expanding macros. They derive serde's traits so that
//! `tests/capi/capi_mirrors.rs` can walk them beside the core's structs and fail on any field
//! the two do not share or a conversion does not carry to its namesake.

#[cfg(feature = "std")]
mod campaign;
mod controller;
mod controller_params;
mod convert;
mod diagnostics;
mod enumeration;
mod ffi;
mod handle;
mod law_params;
mod message;
#[cfg(feature = "std")]
mod plant;
#[cfg(feature = "std")]
mod plant_io;
#[cfg(feature = "std")]
mod plant_params;
mod robot_params;
#[cfg(feature = "std")]
mod scenario;
#[cfg(feature = "std")]
mod simulate;
#[cfg(not(feature = "std"))]
mod single;
#[cfg(feature = "std")]
mod state;
mod status;
mod version;

#[cfg(feature = "std")]
pub use campaign::*;
pub use controller::*;
pub use controller_params::*;
pub use diagnostics::*;
pub use enumeration::*;
pub use law_params::*;
pub use message::{CRF_MESSAGE_CAPACITY, crf_last_error};
#[cfg(feature = "std")]
pub use plant::*;
#[cfg(feature = "std")]
pub use plant_io::*;
#[cfg(feature = "std")]
pub use plant_params::*;
pub use robot_params::*;
#[cfg(feature = "std")]
pub use scenario::*;
#[cfg(feature = "std")]
pub use simulate::*;
#[cfg(feature = "std")]
pub use state::*;
pub use status::*;
pub use version::*;
