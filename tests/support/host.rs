//! An FMI host for the fuzzers and the thread tests: each instance owns its log (freed with it,
//! so millions of instantiate/free cycles leak nothing), and the log keeps the instance name
//! every message arrived with, so a message routed to the wrong instance is caught.

use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr::null;
use std::sync::Mutex;

use crf::fmi::model::ModelDescription;
use crf::fmi2::exports::*;
use crf::fmi2::types::*;

#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub status: fmi2Status,
    pub name: String,
    pub category: String,
    pub text: String,
}

pub type Log = Mutex<Vec<Record>>;

/// logger(env, instanceName, status, category, "%s", text). Non-variadic stand-in for a
/// C-variadic logger: on x86-64 System V the six integer-class arguments travel in the same
/// registers either way (see tests/support/fmi.rs).
unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    text: *const c_char,
) {
    let s = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_string()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    assert_eq!(s(format), "%s", "a message must never be the format string");
    // SAFETY: env is the &Log the host registered with this instance.
    let log = unsafe { &*(env as *const Log) };
    log.lock().unwrap().push(Record {
        status,
        name: s(name),
        category: s(category),
        text: s(text),
    });
}

pub fn callbacks(log: *const Log) -> Box<fmi2CallbackFunctions> {
    super::fmi::callbacks_with(logger, log as *mut c_void)
}

/// One instance with its own log; `c` may be NULL when instantiation was refused.
pub struct Host {
    pub c: fmi2Component,
    pub name: String,
    pub desc: &'static ModelDescription,
    // Boxed so their addresses stay fixed while the FMU holds them.
    pub log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

// SAFETY: an instance is used by one thread at a time (FMI rule); the host moves it whole.
unsafe impl Send for Host {}

impl Host {
    /// fmi2Instantiate with a given GUID (None: NULL) and type; `c` is NULL if refused.
    pub fn instantiate(
        desc: &'static ModelDescription,
        name: &str,
        guid: Option<&str>,
        fmu_type: fmi2Type,
        logging_on: bool,
    ) -> Self {
        let log: Box<Log> = Box::default();
        let cb = callbacks(&*log);
        let cname = CString::new(name).expect("no NUL in the name");
        let cguid = guid.map(|g| CString::new(g).expect("no NUL in the GUID"));
        // SAFETY: valid strings (the FMU copies them) and callbacks that outlive the instance.
        let c = unsafe {
            fmi2Instantiate(
                cname.as_ptr(),
                fmu_type,
                cguid.as_ref().map_or(null(), |g| g.as_ptr()),
                c"file:///tmp/crf resources/".as_ptr(),
                &*cb,
                0,
                fmi2Boolean::from(logging_on),
            )
        };
        // The FMU must not keep pointers into the host's name buffer.
        drop(cname);
        Self {
            c,
            name: name.to_string(),
            desc,
            log,
            _callbacks: cb,
        }
    }

    pub fn new(desc: &'static ModelDescription, name: &str) -> Self {
        let h = Self::instantiate(desc, name, Some(&desc.guid()), fmi2CoSimulation, false);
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

    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: slices of equal length.
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: slices of equal length.
        unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: slices of equal length.
        unsafe { fmi2SetInteger(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// The instance without freeing it (for tests that free by hand).
    pub fn free(&mut self) {
        // SAFETY: our instance (or NULL), freed once.
        unsafe { fmi2FreeInstance(self.c) };
        self.c = std::ptr::null_mut();
    }

    /// fmi2GetFMUstate + serialisation into bytes.
    pub fn serialize(&self) -> Result<Vec<u8>, fmi2Status> {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: st is a fresh slot; the state is freed below.
        unsafe {
            let s = fmi2GetFMUstate(self.c, &mut st);
            if s != fmi2OK {
                return Err(s);
            }
            let mut n = 0usize;
            let mut s = fmi2SerializedFMUstateSize(self.c, st, &mut n);
            let mut bytes = vec![0u8; n];
            if s == fmi2OK {
                s = fmi2SerializeFMUstate(self.c, st, bytes.as_mut_ptr() as *mut fmi2Byte, n);
            }
            assert_eq!(fmi2FreeFMUstate(self.c, &mut st), fmi2OK);
            if s == fmi2OK { Ok(bytes) } else { Err(s) }
        }
    }

    /// fmi2DeSerializeFMUstate; the returned state (NULL on failure) belongs to the caller.
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut st: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: bytes.len() readable bytes (a dangling but aligned pointer when empty).
        let s = unsafe {
            fmi2DeSerializeFMUstate(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                &mut st,
            )
        };
        (s, st)
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        self.free();
    }
}
