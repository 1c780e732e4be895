//! Panic safety of both standards' exports, a binary of its own because it needs
//! `--features fault-injection` (`cargo test -p crf --features fault-injection --test panic`).

#[path = "../support"]
mod support {
    // These hosts serve the FMI binary's tests too; the panic tests drive a part of each.
    #[allow(dead_code)]
    pub mod counting_alloc;
    #[allow(dead_code)]
    pub mod fmi;
    #[allow(dead_code)]
    pub mod fmi2_table;
    #[allow(dead_code)]
    pub mod fmi3;
    pub mod fmi3_calls;
    pub mod panic;
}

mod fmi2_panic;
mod fmi3_panic;
