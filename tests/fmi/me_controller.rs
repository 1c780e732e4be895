//! The controller in Model Exchange (docs/model-exchange.md §4): sampled at the time events
//! startTime + k T, it gives the same u_F bit for bit as the Co-Simulation controller stepped
//! with h = T and fed the same measurements; u_F holds in Continuous-Time Mode whatever the
//! inputs do; a skipped sample is refused; an FMU state saved between samples continues
//! exactly.

use std::ffi::CString;
use std::sync::Mutex;

use crf::control::Algorithm;
use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::models::controller;

use crate::support::fmi::{Fmu, Log, callbacks};

const T: f64 = 1e-3;

/// A measurement that moves every sample, inside the bounds for a while.
fn measurement(k: usize) -> [f64; 4] {
    let t = k as f64 * T;
    [
        0.02 * (3.0 * t).sin(),
        -0.01 * (2.0 * t).cos(),
        0.06 * (3.0 * t).cos(),
        0.02 * (2.0 * t).sin(),
    ]
}

const INPUTS: [u32; 4] = [
    controller::THETA,
    controller::PHI,
    controller::THETA_DOT,
    controller::PHI_DOT,
];
const FORCE: [u32; 2] = [controller::U_F1, controller::U_F2];

/// A Model Exchange instance of the controller, in Event Mode at t = 0.
struct Me {
    c: fmi2Component,
    log: &'static Log,
    _cb: Box<fmi2CallbackFunctions>,
}

impl Me {
    fn new(algorithm: Algorithm) -> Self {
        let log: &'static Log = Box::leak(Box::new(Mutex::new(Vec::new())));
        let cb = callbacks(log);
        let name = CString::new("me").unwrap();
        let guid = CString::new(controller::DESCRIPTION.guid()).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2ModelExchange,
                guid.as_ptr(),
                std::ptr::null(),
                &*cb,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "{:?}", log.lock().unwrap());
        let me = Self { c, log, _cb: cb };
        let alg = algorithm as i32;
        let algorithm_vr = controller::DESCRIPTION.by_name("algorithm").unwrap().vr;
        // SAFETY: a live instance; arrays of one element.
        unsafe {
            assert_eq!(fmi2SetInteger(c, &algorithm_vr, 1, &alg), fmi2OK);
            assert_eq!(fmi2SetReal(c, &controller::SAMPLE_PERIOD, 1, &T), fmi2OK);
        }
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        me
    }

    fn set_inputs(&self, y: [f64; 4]) -> fmi2Status {
        // SAFETY: four value references and four values.
        unsafe { fmi2SetReal(self.c, INPUTS.as_ptr(), 4, y.as_ptr()) }
    }

    fn force(&self) -> [f64; 2] {
        let mut u = [0.0; 2];
        // SAFETY: two value references and room for two values.
        assert_eq!(
            unsafe { fmi2GetReal(self.c, FORCE.as_ptr(), 2, u.as_mut_ptr()) },
            fmi2OK
        );
        u
    }

    /// The event update; returns its status and the next event time.
    fn update(&self) -> (fmi2Status, Option<f64>) {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: fmi2True,
            terminateSimulation: fmi2True,
            nominalsOfContinuousStatesChanged: fmi2True,
            valuesOfContinuousStatesChanged: fmi2True,
            nextEventTimeDefined: fmi2False,
            nextEventTime: 0.0,
        };
        // SAFETY: a live instance and a writable struct.
        let status = unsafe { fmi2NewDiscreteStates(self.c, &mut info) };
        if status == fmi2OK {
            assert_eq!(info.newDiscreteStatesNeeded, fmi2False);
            assert_eq!(info.terminateSimulation, fmi2False);
            assert_eq!(info.valuesOfContinuousStatesChanged, fmi2False);
        }
        (
            status,
            (info.nextEventTimeDefined != fmi2False).then_some(info.nextEventTime),
        )
    }

    /// From the event at the current time through Continuous-Time Mode to the event at `t`,
    /// the inputs drifting on the way.
    fn to_event(&self, t: f64, drift: [f64; 4]) {
        assert_eq!(fmi2EnterContinuousTimeMode(self.c), fmi2OK);
        let held = self.force();
        assert_eq!(fmi2SetTime(self.c, t - 0.5 * T), fmi2OK);
        assert_eq!(self.set_inputs(drift), fmi2OK);
        assert_eq!(self.force(), held, "u_F holds between samples");
        assert_eq!(fmi2SetTime(self.c, t), fmi2OK);
        assert_eq!(fmi2EnterEventMode(self.c), fmi2OK);
    }

    fn last_message(&self) -> String {
        self.log
            .lock()
            .unwrap()
            .last()
            .map(|m| m.2.clone())
            .unwrap_or_default()
    }
}

impl Drop for Me {
    fn drop(&mut self) {
        // SAFETY: freed once.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

#[test]
fn samples_as_time_events_give_the_co_simulation_force_bit_for_bit() {
    for algorithm in Algorithm::ALL {
        let cs = Fmu::new(&controller::DESCRIPTION);
        assert_eq!(cs.set_int("algorithm", algorithm as i32), fmi2OK);
        cs.init(None);
        let me = Me::new(algorithm);
        let mut t = 0.0;
        for k in 0..400 {
            let y = measurement(k);
            cs.set_many(&INPUTS, &y);
            let mut u_cs = [0.0; 2];
            cs.get_many(&FORCE, &mut u_cs);
            assert_eq!(me.set_inputs(y), fmi2OK);
            let (status, next) = me.update();
            assert_eq!(status, fmi2OK, "{}", me.last_message());
            let u_me = me.force();
            assert_eq!(
                u_me.map(f64::to_bits),
                u_cs.map(f64::to_bits),
                "{algorithm:?}, sample {k}: {u_me:?} against {u_cs:?}"
            );
            assert_eq!(cs.step(t, T), fmi2OK);
            let next = next.expect("a sampled model always has a next sample");
            assert_eq!(next, (k + 1) as f64 * T, "sample k + 1 at (k + 1) T");
            // Co-Simulation samples at its own clock, the last point plus h; the master takes
            // the same instant for the event, which the controller accepts as sample k + 1
            // (they differ by a rounding of k T + T against (k + 1) T).
            t += T;
            me.to_event(t, measurement(k + 7));
        }
    }
}

#[test]
fn an_event_past_the_next_sample_is_refused() {
    let me = Me::new(Algorithm::Aftc);
    assert_eq!(me.set_inputs(measurement(0)), fmi2OK);
    assert_eq!(me.update().0, fmi2OK);
    me.to_event(2.5 * T, measurement(1));
    assert_eq!(me.update().0, fmi2Error);
    let text = me.last_message();
    assert!(text.contains("was missed"), "{text}");
    assert_eq!(
        fmi2EnterContinuousTimeMode(me.c),
        fmi2Error,
        "the instance is in Error"
    );
}

#[test]
fn an_fmu_state_between_samples_continues_exactly() {
    let run = |restore_at: Option<usize>| {
        let me = Me::new(Algorithm::Aftc);
        let mut saved: fmi2FMUstate = std::ptr::null_mut();
        let mut forces = Vec::new();
        for k in 0..60 {
            assert_eq!(me.set_inputs(measurement(k)), fmi2OK);
            assert_eq!(me.update().0, fmi2OK);
            forces.push(me.force());
            assert_eq!(fmi2EnterContinuousTimeMode(me.c), fmi2OK);
            if Some(k) == restore_at.map(|r| r - 10) {
                // SAFETY: a live instance and a NULL slot for a new state.
                assert_eq!(unsafe { fmi2GetFMUstate(me.c, &mut saved) }, fmi2OK);
            }
            if Some(k) == restore_at {
                // SAFETY: the state this instance handed out.
                assert_eq!(unsafe { fmi2SetFMUstate(me.c, saved) }, fmi2OK);
                // Replay the ten samples since the save: they must come out the same.
                let replayed = k - 10;
                forces.truncate(replayed + 1);
                for j in replayed + 1..=k {
                    let t = j as f64 * T;
                    assert_eq!(fmi2SetTime(me.c, t), fmi2OK);
                    assert_eq!(fmi2EnterEventMode(me.c), fmi2OK);
                    assert_eq!(me.set_inputs(measurement(j)), fmi2OK);
                    assert_eq!(me.update().0, fmi2OK, "{}", me.last_message());
                    forces.push(me.force());
                    assert_eq!(fmi2EnterContinuousTimeMode(me.c), fmi2OK);
                }
            }
            assert_eq!(fmi2SetTime(me.c, (k + 1) as f64 * T), fmi2OK);
            assert_eq!(fmi2EnterEventMode(me.c), fmi2OK);
        }
        forces
    };
    let straight = run(None);
    let restored = run(Some(40));
    assert_eq!(straight.len(), restored.len());
    for (k, (a, b)) in straight.iter().zip(&restored).enumerate() {
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "sample {k}");
    }
}
