//! Model Exchange allocates nothing once initialised: a closed loop of a Model Exchange plant,
//! integrated by an RK4 of the importer's through SetTime / SetContinuousStates /
//! GetDerivatives (fmi3GetContinuousStateDerivatives) / GetContinuousStates /
//! CompletedIntegratorStep, and a Model Exchange controller sampled at its time events
//! (EnterEventMode, NewDiscreteStates / UpdateDiscreteStates, EnterContinuousTimeMode, with
//! the getters and setters between), across the fault onset and a stuck window, with logging
//! off; through both standards' exports. The counting allocator counts the calling thread.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use std::ptr::null_mut;

use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::fmi3::exports::*;
use crf::fmi3::types::*;
use crf::models::{controller, robot};

use crate::support::counting_alloc::allocations;
use crate::support::fmi::Fmu;
use crate::support::fmi3::Host3;

/// The Model Exchange calls of one standard, each asserting success.
trait MeHost {
    fn set_time(&self, t: f64);
    fn set_states(&self, x: &[f64]);
    fn states(&self, x: &mut [f64]);
    fn derivatives(&self, dx: &mut [f64]);
    fn completed_step(&self);
    fn enter_event_mode(&self);
    /// The discrete-state update until settled: the next time event.
    fn update(&self) -> Option<f64>;
    fn enter_continuous_time_mode(&self);
    fn get(&self, vrs: &[u32], x: &mut [f64]);
    fn set(&self, vrs: &[u32], x: &[f64]);
    fn get_integer(&self, vrs: &[u32], x: &mut [i32]);
    fn get_boolean(&self, vr: u32) -> bool;
    /// Initialisation into Event Mode.
    fn init(&self);
    /// An FMU state taken and freed (it allocates: the counter sees the FMU's allocations).
    fn state_round_trip(&self);
}

impl MeHost for Fmu {
    fn set_time(&self, t: f64) {
        assert_eq!(fmi2SetTime(self.c, t), fmi2OK);
    }
    fn set_states(&self, x: &[f64]) {
        // SAFETY: a slice of its length.
        assert_eq!(
            unsafe { fmi2SetContinuousStates(self.c, x.as_ptr(), x.len()) },
            fmi2OK
        );
    }
    fn states(&self, x: &mut [f64]) {
        // SAFETY: a slice of its length.
        assert_eq!(
            unsafe { fmi2GetContinuousStates(self.c, x.as_mut_ptr(), x.len()) },
            fmi2OK
        );
    }
    fn derivatives(&self, dx: &mut [f64]) {
        // SAFETY: a slice of its length.
        assert_eq!(
            unsafe { fmi2GetDerivatives(self.c, dx.as_mut_ptr(), dx.len()) },
            fmi2OK
        );
    }
    fn completed_step(&self) {
        let (mut event, mut terminate) = (fmi2True, fmi2True);
        // SAFETY: two writable flags.
        let s =
            unsafe { fmi2CompletedIntegratorStep(self.c, fmi2True, &mut event, &mut terminate) };
        assert_eq!((s, event, terminate), (fmi2OK, fmi2False, fmi2False));
    }
    fn enter_event_mode(&self) {
        assert_eq!(fmi2EnterEventMode(self.c), fmi2OK);
    }
    fn update(&self) -> Option<f64> {
        let info = self.settle_event();
        (info.nextEventTimeDefined == fmi2True).then_some(info.nextEventTime)
    }
    fn enter_continuous_time_mode(&self) {
        assert_eq!(fmi2EnterContinuousTimeMode(self.c), fmi2OK);
    }
    fn get(&self, vrs: &[u32], x: &mut [f64]) {
        self.get_many(vrs, x);
    }
    fn set(&self, vrs: &[u32], x: &[f64]) {
        self.set_many(vrs, x);
    }
    fn get_integer(&self, vrs: &[u32], x: &mut [i32]) {
        // SAFETY: slices of equal length.
        assert_eq!(
            unsafe { fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) },
            fmi2OK
        );
    }
    fn get_boolean(&self, vr: u32) -> bool {
        let mut b = fmi2False;
        // SAFETY: one element each.
        assert_eq!(unsafe { fmi2GetBoolean(self.c, &vr, 1, &mut b) }, fmi2OK);
        b != fmi2False
    }
    fn init(&self) {
        Fmu::init(self, None);
    }
    fn state_round_trip(&self) {
        let mut s: fmi2FMUstate = null_mut();
        // SAFETY: a NULL slot asks for a new state, freed right after.
        unsafe {
            assert_eq!(fmi2GetFMUstate(self.c, &mut s), fmi2OK);
            assert_eq!(fmi2FreeFMUstate(self.c, &mut s), fmi2OK);
        }
    }
}

impl MeHost for Host3 {
    fn set_time(&self, t: f64) {
        assert_eq!(fmi3SetTime(self.c, t), fmi3OK);
    }
    fn set_states(&self, x: &[f64]) {
        // SAFETY: a slice of its length.
        assert_eq!(
            unsafe { fmi3SetContinuousStates(self.c, x.as_ptr(), x.len()) },
            fmi3OK
        );
    }
    fn states(&self, x: &mut [f64]) {
        // SAFETY: a slice of its length.
        assert_eq!(
            unsafe { fmi3GetContinuousStates(self.c, x.as_mut_ptr(), x.len()) },
            fmi3OK
        );
    }
    fn derivatives(&self, dx: &mut [f64]) {
        // SAFETY: a slice of its length.
        assert_eq!(
            unsafe { fmi3GetContinuousStateDerivatives(self.c, dx.as_mut_ptr(), dx.len()) },
            fmi3OK
        );
    }
    fn completed_step(&self) {
        let (mut event, mut terminate) = (true, true);
        // SAFETY: two writable flags.
        let s = unsafe { fmi3CompletedIntegratorStep(self.c, true, &mut event, &mut terminate) };
        assert_eq!((s, event, terminate), (fmi3OK, false, false));
    }
    fn enter_event_mode(&self) {
        assert_eq!(fmi3EnterEventMode(self.c), fmi3OK);
    }
    fn update(&self) -> Option<f64> {
        loop {
            let (mut need, mut terminate, mut nominals, mut values) = (true, true, true, true);
            let (mut defined, mut next) = (false, f64::NAN);
            // SAFETY: six writable out-arguments.
            let s = unsafe {
                fmi3UpdateDiscreteStates(
                    self.c,
                    &mut need,
                    &mut terminate,
                    &mut nominals,
                    &mut values,
                    &mut defined,
                    &mut next,
                )
            };
            assert_eq!((s, terminate, nominals), (fmi3OK, false, false));
            if !need {
                return defined.then_some(next);
            }
        }
    }
    fn enter_continuous_time_mode(&self) {
        assert_eq!(fmi3EnterContinuousTimeMode(self.c), fmi3OK);
    }
    fn get(&self, vrs: &[u32], x: &mut [f64]) {
        assert_eq!(self.get_float64(vrs, x), fmi3OK);
    }
    fn set(&self, vrs: &[u32], x: &[f64]) {
        // SAFETY: sized slices.
        let s = unsafe { fmi3SetFloat64(self.c, vrs.as_ptr(), vrs.len(), x.as_ptr(), x.len()) };
        assert_eq!(s, fmi3OK);
    }
    fn get_integer(&self, vrs: &[u32], x: &mut [i32]) {
        // SAFETY: sized slices.
        let s = unsafe { fmi3GetInt32(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr(), x.len()) };
        assert_eq!(s, fmi3OK);
    }
    fn get_boolean(&self, vr: u32) -> bool {
        let mut b = false;
        // SAFETY: one element each.
        assert_eq!(unsafe { fmi3GetBoolean(self.c, &vr, 1, &mut b, 1) }, fmi3OK);
        b
    }
    fn init(&self) {
        Host3::init(self);
    }
    fn state_round_trip(&self) {
        let mut s: fmi3FMUState = null_mut();
        // SAFETY: a NULL slot asks for a new state, freed right after.
        unsafe {
            assert_eq!(fmi3GetFMUState(self.c, &mut s), fmi3OK);
            assert_eq!(fmi3FreeFMUState(self.c, &mut s), fmi3OK);
        }
    }
}

const PLANT_OUT: [u32; 4] = [robot::THETA, robot::PHI, robot::THETA_DOT, robot::PHI_DOT];
const CTRL_IN: [u32; 4] = [
    controller::THETA,
    controller::PHI,
    controller::THETA_DOT,
    controller::PHI_DOT,
];
const FORCE_OUT: [u32; 2] = [controller::U_F1, controller::U_F2];
const FORCE_IN: [u32; 2] = [robot::U_F1, robot::U_F2];
const COUNTERS: [u32; 2] = [controller::SAMPLES_OUTSIDE, controller::BARRIER_CLAMPS];

/// A sample of the controller at the current time (its Event Mode): the plant's state in, the
/// force out to the plant. The next sample time.
fn sample<P: MeHost, C: MeHost>(plant: &P, ctrl: &C) -> Option<f64> {
    let (mut y, mut u, mut n) = ([0.0; 4], [0.0; 2], [0; 2]);
    plant.get(&PLANT_OUT, &mut y);
    ctrl.set(&CTRL_IN, &y);
    let next = ctrl.update();
    ctrl.get(&FORCE_OUT, &mut u);
    ctrl.get_integer(&COUNTERS, &mut n);
    let _ = ctrl.get_boolean(controller::BOUND_OK);
    plant.set(&FORCE_IN, &u);
    next
}

const H: f64 = 1e-3;
const STEPS: usize = 1600;

/// 1.6 s of the loop (fault onset at 1 s, θ stuck over [1.2345 s, 1.5345 s)); returns the
/// allocations after initialisation, the plant's events and the controller's samples.
fn closed_loop<P: MeHost, C: MeHost>(plant: &P, ctrl: &C) -> (usize, usize, usize) {
    plant.init();
    ctrl.init();
    let mut next_ctrl = sample(plant, ctrl);
    let mut next_plant = plant.update();
    plant.enter_continuous_time_mode();
    ctrl.enter_continuous_time_mode();
    let (mut x, mut dx, mut stage) = ([0.0; 4], [[0.0; 4]; 4], [0.0; 4]);
    plant.states(&mut x);
    let (mut events, mut samples) = (0, 1);
    let mut t = 0.0;
    let before = allocations();
    for k in 1..=STEPS {
        let grid = k as f64 * H;
        while t < grid {
            let end = next_plant.filter(|te| *te < grid).unwrap_or(grid);
            let h = end - t;
            let nodes = [
                (t, 0.0),
                (t + 0.5 * h, 0.5 * h),
                (t + 0.5 * h, 0.5 * h),
                (end, h),
            ];
            for (i, (ti, a)) in nodes.into_iter().enumerate() {
                for j in 0..4 {
                    stage[j] = if i == 0 {
                        x[j]
                    } else {
                        x[j] + dx[i - 1][j] * a
                    };
                }
                plant.set_time(ti);
                plant.set_states(&stage);
                plant.derivatives(&mut dx[i]);
            }
            for j in 0..4 {
                x[j] += (dx[0][j] + (dx[1][j] + dx[2][j]) * 2.0 + dx[3][j]) * (h / 6.0);
            }
            t = end;
            plant.set_time(t);
            plant.set_states(&x);
            plant.completed_step();
            ctrl.set_time(t);
            ctrl.completed_step();
            let plant_event = next_plant.is_some_and(|te| te <= t);
            if plant_event {
                plant.enter_event_mode();
                next_plant = plant.update();
                events += 1;
                plant.enter_continuous_time_mode();
                plant.states(&mut x);
            }
            // The plant's force is a continuous input: set in Continuous-Time Mode.
            if next_ctrl.is_some_and(|te| te <= t + 1e-12) {
                ctrl.enter_event_mode();
                next_ctrl = sample(plant, ctrl);
                samples += 1;
                ctrl.enter_continuous_time_mode();
            }
        }
    }
    let during = allocations() - before;
    let after = allocations();
    plant.state_round_trip();
    assert!(
        allocations() > after,
        "the counter counts the FMU's allocations"
    );
    (during, events, samples)
}

fn schedule(set: impl Fn(&str, f64)) {
    set("fault_onset", 1.0);
    set("stuck_start", 1.2345);
    set("stuck_duration", 0.3);
}

#[test]
fn fmi2_model_exchange_allocates_nothing_after_initialisation() {
    let plant = Fmu::new_me(&robot::DESCRIPTION);
    let ctrl = Fmu::new_me(&controller::DESCRIPTION);
    schedule(|n, x| assert_eq!(plant.set(n, x), fmi2OK));
    assert_eq!(plant.set_bool("stuck_enabled", true), fmi2OK);
    let (n, events, samples) = closed_loop(&plant, &ctrl);
    assert_eq!((events, samples), (3, STEPS + 1));
    assert!(plant.messages().is_empty() && ctrl.messages().is_empty());
    assert_eq!(n, 0, "allocations with logging off");
}

#[test]
fn fmi3_model_exchange_allocates_nothing_after_initialisation() {
    let plant = Host3::new_me(&robot::DESCRIPTION, "plant");
    let ctrl = Host3::new_me(&controller::DESCRIPTION, "controller");
    schedule(|n, x| assert_eq!(plant.set(n, x), fmi3OK));
    let vr = plant.vr("stuck_enabled");
    // SAFETY: one element each.
    assert_eq!(unsafe { fmi3SetBoolean(plant.c, &vr, 1, &true, 1) }, fmi3OK);
    let (n, events, samples) = closed_loop(&plant, &ctrl);
    assert_eq!((events, samples), (3, STEPS + 1));
    assert_eq!(plant.log_len() + ctrl.log_len(), 0);
    assert_eq!(n, 0, "allocations with logging off");
}
