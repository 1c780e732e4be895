//! The blob fuzzer's target: an instance of either FMU under either standard, behind one
//! interface, so that one fuzz body checks both standards' deserialisation.

use std::ffi::c_void;

use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::fmi3::exports::*;

use super::world::MODELS;
use crate::support::fmi3::Host3;
use crate::support::host::Host;

/// What the blob fuzzer does with an instance.
pub trait Target {
    /// The deserialise function's name, at the start of its messages.
    fn deserializer(&self) -> &'static str;
    fn deserialize(&self, bytes: &[u8]) -> (i32, *mut c_void);
    fn set_state(&self, state: *mut c_void) -> i32;
    fn free_state(&self, state: *mut c_void);
    fn serialize(&self) -> Result<Vec<u8>, i32>;
    /// (status, text) of every message so far.
    fn messages(&self) -> Vec<(i32, String)>;
}

impl Target for Host {
    fn deserializer(&self) -> &'static str {
        "fmi2DeSerializeFMUstate"
    }
    fn deserialize(&self, bytes: &[u8]) -> (i32, *mut c_void) {
        Host::deserialize(self, bytes)
    }
    fn set_state(&self, state: *mut c_void) -> i32 {
        // SAFETY: a state this instance's FMU handed out.
        unsafe { fmi2SetFMUstate(self.c, state) }
    }
    fn free_state(&self, mut state: *mut c_void) {
        // SAFETY: as above, freed once.
        unsafe { fmi2FreeFMUstate(self.c, &mut state) };
    }
    fn serialize(&self) -> Result<Vec<u8>, i32> {
        Host::serialize(self)
    }
    fn messages(&self) -> Vec<(i32, String)> {
        self.records()
            .into_iter()
            .map(|r| (r.status, r.text))
            .collect()
    }
}

impl Target for Host3 {
    fn deserializer(&self) -> &'static str {
        "fmi3DeserializeFMUState"
    }
    fn deserialize(&self, bytes: &[u8]) -> (i32, *mut c_void) {
        Host3::deserialize(self, bytes)
    }
    fn set_state(&self, state: *mut c_void) -> i32 {
        // SAFETY: a state this instance's FMU handed out.
        unsafe { fmi3SetFMUState(self.c, state) }
    }
    fn free_state(&self, mut state: *mut c_void) {
        // SAFETY: as above, freed once.
        unsafe { fmi3FreeFMUState(self.c, &mut state) };
    }
    fn serialize(&self) -> Result<Vec<u8>, i32> {
        Host3::serialize(self)
    }
    fn messages(&self) -> Vec<(i32, String)> {
        self.records()
            .into_iter()
            .map(|r| (r.status, r.text))
            .collect()
    }
}

/// An instance of FMU `model` under FMI 2.0 (`fmi3` false) or 3.0, in the state `which`
/// (0 Instantiated, 1 Step Mode, 2 Terminated).
pub fn target(model: usize, which: u8, fmi3: bool) -> Box<dyn Target> {
    let desc = MODELS[model];
    if fmi3 {
        let h = Host3::new(desc, "target");
        if which > 0 {
            h.init();
        }
        if which > 1 {
            assert_eq!(fmi3Terminate(h.c), 0);
        }
        return Box::new(h);
    }
    let h = Host::new(desc, "target");
    if which > 0 {
        assert_eq!(fmi2SetupExperiment(h.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(h.c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(h.c), fmi2OK);
    }
    if which > 1 {
        assert_eq!(fmi2Terminate(h.c), fmi2OK);
    }
    Box::new(h)
}

/// A seed (an FMI 2.0 blob) as FMI 3.0 writes it: the same frame with the standard's bit in the
/// kind (bytes 6..8, `Standard::state_kind`), resealed.
pub fn as_fmi3(blob: &[u8]) -> Vec<u8> {
    let mut b = blob.to_vec();
    b[7] |= 0x01;
    super::generate::reseal(&mut b);
    b
}
