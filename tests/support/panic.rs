//! The panic-safety check, written once for both standards (`tests/panic/fmi2_panic.rs`,
//! `tests/panic/fmi3_panic.rs`, which need `--features fault-injection`): a panic forced inside
//! the model at each place the FMI layer enters it comes back as the standard's Fatal with a log
//! message; the process goes on, the instance is Fatal and refuses every function but
//! FreeInstance, FreeInstance still releases it, and another instance of the model is untouched.
//! The same for a Model Exchange instance ([`me_panics_become_fatal`]): a panic inside
//! GetDerivatives or the discrete-state update.
//! A standard's test implements [`PanicHost`] (and [`MePanicHost`]) over its exports; the binary mounts
//! `support/counting_alloc.rs` beside this module, which installs the allocator that sees a free.

use std::ffi::c_int;

use crf::fmi::fault::{MARKER, Site};
use crf::fmi::instance::Instance;
use crf::fmi::model::ModelDescription;
use crf::fmi::state::State;

use super::counting_alloc::live_bytes;

pub const SITES: [Site; 4] = [Site::Build, Site::Outputs, Site::Step, Site::Save];

/// A message the FMU logged: status, category, text.
pub type Message = (c_int, String, String);

/// One instance of a model, driven through one standard's exports.
pub trait PanicHost: Sized {
    /// The standard's fmi?Error and fmi?Fatal.
    const ERROR: c_int;
    const FATAL: c_int;
    /// What the refused calls need (an FMU state of the model, its bytes).
    type Args;

    fn new(desc: &'static ModelDescription) -> Self;
    fn args(desc: &'static ModelDescription) -> Self::Args;
    /// Initialised, ready for the first step at t = 0.
    fn init(&self);
    /// A step from t over 1 ms, which must succeed, then the first real output as bits.
    fn step_output(&self, t: f64) -> u64;
    /// Drives the instance to just before the model is entered at `site`, arms it, and makes
    /// that call: the function's name and status.
    fn panic_at(&self, site: Site) -> (&'static str, c_int);
    fn messages(&self) -> Vec<Message>;
    fn state(&self) -> State;
    /// Every instance function of the standard but FreeInstance.
    fn functions() -> Vec<&'static str>;
    /// Calls `function` with valid arguments; frees any FMU state it creates.
    fn call_valid(&self, function: &str, args: &Self::Args) -> c_int;
    /// The standard's FreeInstance, and nothing else (the host's own log stays).
    fn free(&mut self);
}

/// An instance's output after each of steps k0..k0 + n (at t = k·1 ms), as bits.
fn run<H: PanicHost>(h: &H, k0: usize, n: usize) -> Vec<u64> {
    (k0..k0 + n)
        .map(|k| h.step_output(k as f64 * 1e-3))
        .collect()
}

pub fn panics_become_fatal<H: PanicHost>(desc: &'static ModelDescription) {
    let clean = H::new(desc);
    clean.init();
    let expected = run(&clean, 0, 40);
    let args = H::args(desc);
    for site in SITES {
        let bystander = H::new(desc);
        bystander.init();
        let first_half = run(&bystander, 0, 20);

        let mut f = H::new(desc);
        let (function, status) = f.panic_at(site);
        let at = format!("{} {site:?}", desc.model_name);
        assert_fatal(&mut f, function, status, &args, &at);

        // Another instance of the same model is untouched: its run is that of a clean one.
        let mut whole = first_half;
        whole.extend(run(&bystander, 20, 20));
        assert_eq!(whole, expected, "{at}: bystander");
    }
}

/// What a panic inside `function`, which returned `status`, must leave: fmi?Fatal, the message
/// logged, an instance in Fatal that refuses every function but FreeInstance, and that
/// FreeInstance releases.
pub fn assert_fatal<H: PanicHost>(
    f: &mut H,
    function: &str,
    status: c_int,
    args: &H::Args,
    at: &str,
) {
    assert_eq!(status, H::FATAL, "{at}: {:?}", f.messages());
    let (st, category, text) = f.messages().last().cloned().unwrap();
    assert_eq!(
        (st, category.as_str()),
        (H::FATAL, "logStatusError"),
        "{at}"
    );
    assert!(
        text.starts_with(&format!("{function}: internal error, instance unusable"))
            && text.contains(MARKER),
        "{at}: {text}"
    );
    assert_eq!(f.state(), State::Fatal, "{at}");

    // Every function is refused in Fatal, and the instance stays Fatal.
    for function in H::functions() {
        let before = f.messages().len();
        let status = f.call_valid(function, args);
        assert_eq!(status, H::ERROR, "{at}: {function}");
        let new = &f.messages()[before..];
        assert!(
            new.len() == 1 && new[0].2.starts_with(&format!("{function}: illegal call")),
            "{at}: {function}: {new:?}"
        );
        assert_eq!(f.state(), State::Fatal, "{at}: {function}");
    }

    // FreeInstance releases a Fatal instance: at least the instance itself goes back to
    // the allocator (a refused free would keep it).
    let held = live_bytes();
    f.free();
    let released = held - live_bytes();
    assert!(
        released >= size_of::<Instance>() as isize,
        "{at}: FreeInstance released {released} bytes"
    );
}

/// A Model Exchange instance of a standard, for [`me_panics_become_fatal`].
pub trait MePanicHost: PanicHost {
    fn new_me(desc: &'static ModelDescription) -> Self;
    /// [`PanicHost::args`] from a Model Exchange instance.
    fn me_args(desc: &'static ModelDescription) -> Self::Args;
    /// Initialised, the initial event settled, in Continuous-Time Mode at t = 0.
    fn run_me(&self);
    /// From Continuous-Time Mode at t = 0, arms `site` and makes the call that enters the
    /// model there: GetDerivatives (fmi3GetContinuousStateDerivatives) for `Outputs`, in Event
    /// Mode the discrete-state update for `Step`. The function's name and status.
    fn me_panic_at(&self, site: Site) -> (&'static str, c_int);
    /// At `t` in Continuous-Time Mode: the derivatives and the first real output, as bits.
    fn me_output(&self, t: f64) -> Vec<u64>;
}

/// The check of [`panics_become_fatal`] for Model Exchange: a panic inside GetDerivatives
/// (fault site `Outputs`) and inside the discrete-state update (`Step`) is Fatal for that
/// instance only.
pub fn me_panics_become_fatal<H: MePanicHost>(desc: &'static ModelDescription) {
    let args = H::me_args(desc);
    let times = [0.0, 0.25, 0.5];
    let clean = H::new_me(desc);
    clean.run_me();
    let expected: Vec<_> = times.iter().map(|t| clean.me_output(*t)).collect();
    for site in [Site::Outputs, Site::Step] {
        let bystander = H::new_me(desc);
        bystander.run_me();
        let first = bystander.me_output(times[0]);
        let mut f = H::new_me(desc);
        f.run_me();
        let (function, status) = f.me_panic_at(site);
        let at = format!("{} (Model Exchange) {site:?}", desc.model_name);
        assert_fatal(&mut f, function, status, &args, &at);
        let mut seen = vec![first];
        seen.extend(times[1..].iter().map(|t| bystander.me_output(*t)));
        assert_eq!(seen, expected, "{at}: bystander");
    }
}
