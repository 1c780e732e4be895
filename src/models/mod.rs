//! The two FMUs, one variable table each, bound to the core: `ContinuumRobot` (the plant) and
//! `AftcController` (the controllers). Both live in the same shared library; `fmi2Instantiate`
//! picks the model by GUID.

pub mod bind;
pub mod controller;
pub mod pages;
pub mod robot;
pub mod terminals;

use crate::fmi::model::ModelDescription;

pub static MODELS: [&ModelDescription; 2] = [&robot::DESCRIPTION, &controller::DESCRIPTION];

/// The events of one step, kept as data until `take_event` formats them (only when logEvents is
/// on): a fixed array, so fmi2DoStep never allocates. `N` is the most one step can raise.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Events<E: Copy, const N: usize> {
    items: [Option<E>; N],
    len: usize,
}

impl<E: Copy, const N: usize> Events<E, N> {
    pub const fn new() -> Self {
        Self {
            items: [None; N],
            len: 0,
        }
    }

    pub fn push(&mut self, e: E) {
        debug_assert!(self.len < N, "more events in one step than N");
        if let Some(slot) = self.items.get_mut(self.len) {
            *slot = Some(e);
            self.len += 1;
        }
    }

    /// Hands every event to `f` in the order raised and empties the queue.
    pub fn drain(&mut self, mut f: impl FnMut(E)) {
        for slot in &mut self.items[..self.len] {
            if let Some(e) = slot.take() {
                f(e);
            }
        }
        self.len = 0;
    }
}

/// "theta" or "phi" for a joint index 0 or 1.
pub(crate) fn joint_name(i: usize) -> &'static str {
    if i == 0 { "theta" } else { "phi" }
}
