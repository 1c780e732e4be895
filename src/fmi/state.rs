//! The instance states of both standards' state machines, Co-Simulation and Model Exchange, and
//! what an adapter's function table provides to the shared call driver
//! ([`crate::fmi::ffi::call`]).
//!
//! The states are FMI 2.0's (§3.2.3 for Model Exchange, §4.2.4 for Co-Simulation); FMI 3.0
//! without clocks or structural parameters visits the same ones under other names: Step Mode is
//! `StepComplete` (between two steps), and Configuration, Clock Activation and Intermediate
//! Update Mode are never entered (their entry functions are refused). A Co-Simulation instance
//! never enters Event or Continuous-Time Mode, a Model Exchange instance never a step state.

/// Instance states. Steps are synchronous, so `StepInProgress` is never entered.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum State {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 3,
    StepInProgress = 4,
    StepFailed = 5,
    StepCanceled = 6,
    Terminated = 7,
    Error = 8,
    Fatal = 9,
    /// Model Exchange: discrete states change, time stands still (FMI 2.0 §3.2.3, FMI 3.0 §3.2).
    EventMode = 10,
    /// Model Exchange: the importer's solver integrates the continuous states.
    ContinuousTimeMode = 11,
}

impl State {
    /// Every state, in the order of their numbers.
    pub const ALL: [State; 11] = {
        use State::*;
        [
            Instantiated,
            InitializationMode,
            StepComplete,
            StepInProgress,
            StepFailed,
            StepCanceled,
            Terminated,
            Error,
            Fatal,
            EventMode,
            ContinuousTimeMode,
        ]
    };

    pub const fn bit(self) -> u16 {
        1 << (self as u8)
    }

    pub fn from_u8(x: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|s| *s as u8 == x)
    }
}

pub const fn mask(states: &[State]) -> u16 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

/// One standard's instance functions: their names, allowed states and interface type.
pub trait Api: Copy {
    fn name(self) -> &'static str;
    fn allowed_in(self, state: State) -> bool;
    /// The interface type the function belongs to, or None for the functions both have: a
    /// Model Exchange function on a Co-Simulation instance (or the reverse) is an illegal call
    /// in every state, since the standard's table of the instance's interface has no row for
    /// it.
    fn interface(self) -> Option<super::Interface>;
}

/// Implements [`Api`] for an adapter's `Function` from its inherent `name` and `allowed_in`
/// (kept inherent so callers need not import the trait).
macro_rules! impl_api {
    ($f:ty) => {
        impl $crate::fmi::state::Api for $f {
            fn name(self) -> &'static str {
                <$f>::name(self)
            }
            fn allowed_in(self, state: $crate::fmi::state::State) -> bool {
                <$f>::allowed_in(self, state)
            }
            fn interface(self) -> Option<$crate::fmi::Interface> {
                <$f>::interface(self)
            }
        }
    };
}
pub(crate) use impl_api;
