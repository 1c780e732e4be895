//! An FMI 3.0 host for the Rust-side tests and the fuzzer: each instance owns its log (the
//! `instanceEnvironment` passed to `logMessage`, so a message routed to another instance's log is
//! caught), and its state can be read through the rlib.

use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use crf::fmi::instance::Instance;
use crf::fmi::model::ModelDescription;
use crf::fmi::state::State;
use crf::fmi3::exports::*;
use crf::fmi3::types::*;

#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub status: fmi3Status,
    pub category: String,
    pub text: String,
}

pub type Log = Mutex<Vec<Record>>;

unsafe extern "C" fn log_message(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    let s = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_string()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: env is the &Log the host registered with this instance.
    let log = unsafe { &*(env as *const Log) };
    log.lock().unwrap().push(Record {
        status,
        category: s(category),
        text: s(message),
    });
}

/// What fmi3InstantiateCoSimulation is asked for besides the model.
#[derive(Debug, Clone, Default)]
pub struct Options {
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
    pub required_intermediate: Vec<u32>,
    pub logging_on: bool,
}

/// One instance with its own log; `c` is NULL when instantiation was refused.
pub struct Host3 {
    pub c: fmi3Instance,
    pub desc: &'static ModelDescription,
    pub log: Box<Log>,
}

// SAFETY: an instance is used by one thread at a time (FMI rule); the host moves it whole.
unsafe impl Send for Host3 {}

impl Host3 {
    /// fmi3InstantiateCoSimulation with a given name and token (None: NULL).
    pub fn instantiate(
        desc: &'static ModelDescription,
        name: Option<&str>,
        token: Option<&str>,
        o: &Options,
    ) -> Self {
        let log: Box<Log> = Box::default();
        let cname = name.map(|n| CString::new(n).expect("no NUL in the name"));
        let ctoken = token.map(|t| CString::new(t).expect("no NUL in the token"));
        // SAFETY: valid strings (the FMU copies them), a log that outlives the instance.
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                cname.as_ref().map_or(null(), |n| n.as_ptr()),
                ctoken.as_ref().map_or(null(), |t| t.as_ptr()),
                c"/tmp/crf resources/".as_ptr(),
                false,
                o.logging_on,
                o.event_mode_used,
                o.early_return_allowed,
                o.required_intermediate.as_ptr(),
                o.required_intermediate.len(),
                &*log as *const Log as *mut c_void,
                Some(log_message),
                None,
            )
        };
        // The FMU must not keep pointers into the host's buffers.
        drop((cname, ctoken));
        Self { c, desc, log }
    }

    /// fmi3InstantiateModelExchange with a given name and token (None: NULL).
    pub fn instantiate_me(
        desc: &'static ModelDescription,
        name: Option<&str>,
        token: Option<&str>,
        logging_on: bool,
    ) -> Self {
        let log: Box<Log> = Box::default();
        let cname = name.map(|n| CString::new(n).expect("no NUL in the name"));
        let ctoken = token.map(|t| CString::new(t).expect("no NUL in the token"));
        // SAFETY: valid strings (the FMU copies them), a log that outlives the instance.
        let c = unsafe {
            fmi3InstantiateModelExchange(
                cname.as_ref().map_or(null(), |n| n.as_ptr()),
                ctoken.as_ref().map_or(null(), |t| t.as_ptr()),
                c"/tmp/crf resources/".as_ptr(),
                false,
                logging_on,
                &*log as *const Log as *mut c_void,
                Some(log_message),
            )
        };
        drop((cname, ctoken));
        Self { c, desc, log }
    }

    /// A Model Exchange instance of `desc`.
    pub fn new_me(desc: &'static ModelDescription, name: &str) -> Self {
        let h = Self::instantiate_me(desc, Some(name), Some(&desc.guid()), false);
        assert!(!h.c.is_null(), "instantiate failed: {:?}", h.records());
        h
    }

    pub fn new(desc: &'static ModelDescription, name: &str) -> Self {
        let h = Self::instantiate(desc, Some(name), Some(&desc.guid()), &Options::default());
        assert!(!h.c.is_null(), "instantiate failed: {:?}", h.records());
        h
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.desc
            .by_name(name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .vr
    }

    pub fn records(&self) -> Vec<Record> {
        self.log.lock().unwrap().clone()
    }

    pub fn log_len(&self) -> usize {
        self.log.lock().unwrap().len()
    }

    /// The instance's state, read through the rlib (the C API has no such query).
    pub fn state(&self) -> State {
        // SAFETY: a live instance of ours.
        unsafe { (*(self.c as *const Instance)).state }
    }

    pub fn init(&self) {
        assert_eq!(
            fmi3EnterInitializationMode(self.c, false, 0.0, 0.0, false, 0.0),
            fmi3OK,
            "{:?}",
            self.records()
        );
        assert_eq!(fmi3ExitInitializationMode(self.c), fmi3OK);
    }

    pub fn set(&self, name: &str, x: f64) -> fmi3Status {
        let vr = self.vr(name);
        // SAFETY: one element each.
        unsafe { fmi3SetFloat64(self.c, &vr, 1, &x, 1) }
    }

    pub fn get(&self, name: &str) -> f64 {
        let vr = self.vr(name);
        let mut x = f64::NAN;
        // SAFETY: one element each.
        let s = unsafe { fmi3GetFloat64(self.c, &vr, 1, &mut x, 1) };
        assert_eq!(s, fmi3OK, "{:?}", self.records());
        x
    }

    pub fn get_float64(&self, vrs: &[u32], out: &mut [f64]) -> fmi3Status {
        // SAFETY: sized slices.
        unsafe { fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }
    }

    /// fmi3DoStep; returns the status and `lastSuccessfulTime` (NaN when the call was refused
    /// before it started: fmi3Error leaves out-arguments undefined), checking that a step that
    /// ran reports no event, no termination request and no early return.
    pub fn step(&self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut ev, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: four writable out-arguments.
        let s = unsafe {
            fmi3DoStep(
                self.c, t, h, false, &mut ev, &mut term, &mut early, &mut last,
            )
        };
        if last.is_nan() {
            assert_eq!(
                s, fmi3Error,
                "fmi3DoStep returned {s} without lastSuccessfulTime"
            );
        } else {
            assert!(!ev && !term && !early, "DoStep flags: {ev} {term} {early}");
        }
        (s, last)
    }

    /// fmi3GetFMUState + serialisation into bytes.
    pub fn serialize(&self) -> Result<Vec<u8>, fmi3Status> {
        let mut st: fmi3FMUState = null_mut();
        // SAFETY: st is a fresh slot; the state is freed below.
        unsafe {
            let s = fmi3GetFMUState(self.c, &mut st);
            if s != fmi3OK {
                return Err(s);
            }
            let mut n = 0usize;
            let mut s = fmi3SerializedFMUStateSize(self.c, st, &mut n);
            let mut bytes = vec![0u8; n];
            if s == fmi3OK {
                s = fmi3SerializeFMUState(self.c, st, bytes.as_mut_ptr(), n);
            }
            let mut st2 = st;
            if fmi3FreeFMUState(self.c, &mut st2) != fmi3OK {
                // A failed call left the instance Terminated, where freeing still works.
                panic!("fmi3FreeFMUState failed: {:?}", self.records());
            }
            if s == fmi3OK { Ok(bytes) } else { Err(s) }
        }
    }

    /// fmi3DeserializeFMUState; the returned state (NULL on failure) belongs to the caller.
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi3Status, fmi3FMUState) {
        let mut st: fmi3FMUState = null_mut();
        // SAFETY: bytes.len() readable bytes.
        let s = unsafe { fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut st) };
        (s, st)
    }

    pub fn free(&mut self) {
        // SAFETY: our instance (or NULL), freed once.
        unsafe { fmi3FreeInstance(self.c) };
        self.c = null_mut();
    }
}

impl Drop for Host3 {
    fn drop(&mut self) {
        self.free();
    }
}
