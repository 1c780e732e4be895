//! Test-only fault injection, compiled only with the cargo feature `fault-injection` (never in
//! the shipped build, `make fmu`): a test arms a site on its own thread, and the next time the
//! FMI layer enters the model there, the model panics. This is how the panic barrier of every
//! export is shown to turn a panic into fmi2Fatal and a log message instead of an abort.

use std::cell::Cell;

/// The panic message; tests look for it in the log, and the packer's test for its absence in
/// the shipped binaries.
pub const MARKER: &str = "crf fault injection: forced panic";

/// Where the model is entered.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Site {
    /// Building the model from its parameters (fmi2ExitInitializationMode, reading outputs in
    /// initialisation mode).
    Build,
    /// Computing the outputs (the getters).
    Outputs,
    /// One communication step (fmi2DoStep).
    Step,
    /// Writing the model's state (fmi2GetFMUstate).
    Save,
}

thread_local! {
    static ARMED: Cell<Option<Site>> = const { Cell::new(None) };
}

/// The next entry into the model at `site` on this thread panics (once).
pub fn arm(site: Site) {
    ARMED.with(|a| a.set(Some(site)));
}

pub fn disarm() {
    ARMED.with(|a| a.set(None));
}

/// Called by the FMI layer where it enters the model.
pub(crate) fn trip(site: Site) {
    if ARMED.with(|a| a.get()) == Some(site) {
        ARMED.with(|a| a.set(None));
        panic!("{MARKER} at {site:?}");
    }
}
