//! A minimal FMI 2.0 master over the exported functions, for the Rust-side tests.

use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

use crf::fmi::model::ModelDescription;
use crf::fmi2::exports::*;
use crf::fmi2::types::*;

/// Messages the logger received: (status, category, text).
pub type Log = Mutex<Vec<(fmi2Status, String, String)>>;

/// The logger as the FMU calls it: logger(env, name, status, category, "%s", text). On x86-64
/// System V a variadic call passes these six integer-class arguments in registers exactly like a
/// non-variadic one, so this non-variadic function can stand in for a C-variadic logger (Rust
/// cannot define C-variadic functions on stable). The fmpy tests use a real variadic one.
unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    text: *const c_char,
) {
    // SAFETY: env is the &Log we passed; the strings are NUL-terminated.
    unsafe {
        let log = &*(env as *const Log);
        let format = CStr::from_ptr(format).to_string_lossy().into_owned();
        assert_eq!(format, "%s", "the message must never be the format string");
        log.lock().unwrap().push((
            status,
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(text).to_string_lossy().into_owned(),
        ));
    }
}

pub fn callbacks(log: &'static Log) -> Box<fmi2CallbackFunctions> {
    callbacks_with(logger, log as *const Log as *mut c_void)
}

/// A logger with the fixed signature the FMU calls it with (see `logger`).
pub type FixedLogger = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

/// Callbacks with `logger` in the C-variadic slot and `env` as the component environment; no
/// allocator (FMI 2.0 lets the FMU use its own).
pub fn callbacks_with(logger: FixedLogger, env: *mut c_void) -> Box<fmi2CallbackFunctions> {
    type Variadic = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    );
    // SAFETY: see `logger` (x86-64 System V register convention).
    let variadic = unsafe { std::mem::transmute::<FixedLogger, Variadic>(logger) };
    Box::new(fmi2CallbackFunctions {
        logger: Some(variadic),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: env,
    })
}

pub struct Fmu {
    pub c: fmi2Component,
    pub log: &'static Log,
    _callbacks: Box<fmi2CallbackFunctions>,
    pub desc: &'static ModelDescription,
}

impl Fmu {
    pub fn new(desc: &'static ModelDescription) -> Self {
        let log: &'static Log = Box::leak(Box::new(Mutex::new(Vec::new())));
        Self::with_callbacks(desc, log, callbacks(log))
    }

    /// A Model Exchange instance.
    pub fn new_me(desc: &'static ModelDescription) -> Self {
        let log: &'static Log = Box::leak(Box::new(Mutex::new(Vec::new())));
        Self::of_type(desc, log, callbacks(log), fmi2ModelExchange)
    }

    /// An instance whose messages go to the master's own callbacks (`log` then stays empty).
    pub fn with_callbacks(
        desc: &'static ModelDescription,
        log: &'static Log,
        cb: Box<fmi2CallbackFunctions>,
    ) -> Self {
        Self::of_type(desc, log, cb, fmi2CoSimulation)
    }

    /// An instance of the interface type `fmu_type` (fmi2ModelExchange or fmi2CoSimulation).
    pub fn of_type(
        desc: &'static ModelDescription,
        log: &'static Log,
        cb: Box<fmi2CallbackFunctions>,
        fmu_type: fmi2Type,
    ) -> Self {
        let name = CString::new("test").unwrap();
        let guid = CString::new(desc.guid()).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                std::ptr::null(),
                &*cb,
                0,
                0,
            )
        };
        assert!(
            !c.is_null(),
            "instantiate failed: {:?}",
            log.lock().unwrap()
        );
        Self {
            c,
            log,
            _callbacks: cb,
            desc,
        }
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.desc
            .by_name(name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .vr
    }

    pub fn init(&self, stop: Option<f64>) {
        assert_eq!(
            fmi2SetupExperiment(
                self.c,
                0,
                0.0,
                0.0,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0)
            ),
            fmi2OK
        );
        assert_eq!(fmi2EnterInitializationMode(self.c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(self.c), fmi2OK);
    }

    pub fn set(&self, name: &str, x: f64) -> fmi2Status {
        let vr = self.vr(name);
        // SAFETY: one element each.
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }

    pub fn set_int(&self, name: &str, x: i32) -> fmi2Status {
        let vr = self.vr(name);
        // SAFETY: one element each.
        unsafe { fmi2SetInteger(self.c, &vr, 1, &x) }
    }

    pub fn set_bool(&self, name: &str, x: bool) -> fmi2Status {
        let vr = self.vr(name);
        let x = i32::from(x);
        // SAFETY: one element each.
        unsafe { fmi2SetBoolean(self.c, &vr, 1, &x) }
    }

    pub fn get(&self, name: &str) -> f64 {
        let vr = self.vr(name);
        let mut x = f64::NAN;
        // SAFETY: one element each.
        assert_eq!(
            unsafe { fmi2GetReal(self.c, &vr, 1, &mut x) },
            fmi2OK,
            "{:?}",
            self.messages()
        );
        x
    }

    pub fn get_many(&self, vrs: &[u32], out: &mut [f64]) {
        // SAFETY: slices of equal length.
        assert_eq!(
            unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) },
            fmi2OK
        );
    }

    pub fn set_many(&self, vrs: &[u32], values: &[f64]) {
        // SAFETY: slices of equal length.
        assert_eq!(
            unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) },
            fmi2OK
        );
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        fmi2DoStep(self.c, t, h, 1)
    }

    /// Model Exchange in Event Mode: fmi2NewDiscreteStates until no new discrete states are
    /// needed; the last event info.
    pub fn settle_event(&self) -> fmi2EventInfo {
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: fmi2True,
            terminateSimulation: fmi2False,
            nominalsOfContinuousStatesChanged: fmi2False,
            valuesOfContinuousStatesChanged: fmi2False,
            nextEventTimeDefined: fmi2False,
            nextEventTime: f64::NAN,
        };
        loop {
            // SAFETY: a writable struct.
            let status = unsafe { fmi2NewDiscreteStates(self.c, &mut info) };
            assert_eq!(status, fmi2OK, "{:?}", self.messages());
            if info.newDiscreteStatesNeeded == fmi2False {
                return info;
            }
        }
    }

    /// Model Exchange: sets the time and the continuous states, returns the derivatives.
    pub fn derivatives_at(&self, t: f64, x: &[f64; 4]) -> [f64; 4] {
        let mut dx = [f64::NAN; 4];
        assert_eq!(fmi2SetTime(self.c, t), fmi2OK, "{:?}", self.messages());
        // SAFETY: arrays of four.
        unsafe {
            assert_eq!(fmi2SetContinuousStates(self.c, x.as_ptr(), 4), fmi2OK);
            assert_eq!(
                fmi2GetDerivatives(self.c, dx.as_mut_ptr(), 4),
                fmi2OK,
                "{:?}",
                self.messages()
            );
        }
        dx
    }

    pub fn messages(&self) -> Vec<(fmi2Status, String, String)> {
        self.log.lock().unwrap().clone()
    }

    pub fn last_message(&self) -> String {
        self.messages()
            .last()
            .map(|m| m.2.clone())
            .unwrap_or_default()
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: our instance, freed once.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

/// Plant and controller FMUs connected in the native runner's order (Gauss-Seidel).
pub struct Loop {
    pub plant: Fmu,
    pub ctrl: Fmu,
    x: [f64; 4],
    u: [f64; 2],
}

const PLANT_OUT: [u32; 4] = {
    use crf::models::robot::*;
    [THETA, PHI, THETA_DOT, PHI_DOT]
};
const CTRL_IN: [u32; 4] = {
    use crf::models::controller::*;
    [THETA, PHI, THETA_DOT, PHI_DOT]
};

impl Loop {
    pub fn new(algorithm: i32) -> Self {
        use crf::models::{controller, robot};
        let plant = Fmu::new(&robot::DESCRIPTION);
        let ctrl = Fmu::new(&controller::DESCRIPTION);
        Self::of(plant, ctrl, algorithm)
    }

    /// The loop over two instantiated FMUs: sets the algorithm, initialises both.
    pub fn of(plant: Fmu, ctrl: Fmu, algorithm: i32) -> Self {
        assert_eq!(ctrl.set_int("algorithm", algorithm), fmi2OK);
        plant.init(None);
        ctrl.init(None);
        Self {
            plant,
            ctrl,
            x: [0.0; 4],
            u: [0.0; 2],
        }
    }

    /// At a communication point: the plant's state into the controller, its force back.
    pub fn exchange(&mut self) {
        use crf::models::{controller, robot};
        self.plant.get_many(&PLANT_OUT, &mut self.x);
        self.ctrl.set_many(&CTRL_IN, &self.x);
        self.ctrl
            .get_many(&[controller::U_F1, controller::U_F2], &mut self.u);
        self.plant.set_many(&[robot::U_F1, robot::U_F2], &self.u);
    }

    /// Both FMUs from t over h.
    pub fn step(&self, t: f64, h: f64) {
        assert_eq!(self.plant.step(t, h), fmi2OK, "{:?}", self.plant.messages());
        assert_eq!(self.ctrl.step(t, h), fmi2OK, "{:?}", self.ctrl.messages());
    }
}

/// The paper scenario's closed loop through the two FMUs with the runner's clock (t += h);
/// returns e1 of every sample.
pub fn closed_loop(algorithm: i32, t_end: f64) -> Vec<[f64; 2]> {
    use crf::models::controller::E1_1;
    let mut l = Loop::new(algorithm);
    let (h, n) = (1e-3, (t_end / 1e-3).round() as usize);
    let mut e1 = Vec::with_capacity(n + 1);
    let mut t = 0.0;
    for k in 0..=n {
        l.exchange();
        let mut e = [0.0; 2];
        l.ctrl.get_many(&[E1_1, E1_1 + 1], &mut e);
        e1.push(e);
        if k < n {
            l.step(t, h);
            t += h;
        }
    }
    e1
}
