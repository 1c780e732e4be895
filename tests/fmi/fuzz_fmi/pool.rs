//! The FMU state objects and serialised blobs a sequence fuzzer holds, and the checks of their
//! bookkeeping, for both standards (`S`: what the world's shadow knows of the instance state
//! each holds).

use std::ffi::c_void;

use proptest::test_runner::TestCaseError;

use super::generate::{Mutation, mutate};
use super::world::STATE_SLOTS;

/// An FMU state object: its pointer, model and owner (the world's id of the instance that made
/// it: only that instance may use or free it, and freeing the instance frees it), the shadow's
/// view `S` of what it holds, and the blob it was deserialised from (serialising it again must
/// give those bytes).
pub struct Saved<S> {
    pub ptr: *mut c_void,
    pub model: usize,
    pub owner: u64,
    pub state: S,
    pub from: Option<Vec<u8>>,
}

pub struct Blob<S> {
    pub bytes: Vec<u8>,
    pub model: usize,
    pub state: S,
}

pub struct Pool<S> {
    pub saved: Vec<Option<Saved<S>>>,
    pub blobs: Vec<Blob<S>>,
}

impl<S: Clone> Pool<S> {
    pub fn new() -> Self {
        Self {
            saved: (0..STATE_SLOTS).map(|_| None).collect(),
            blobs: Vec::new(),
        }
    }

    /// The pointer in slot `j` (NULL when empty): what get/set/free/serialise are given.
    pub fn ptr(&self, j: usize) -> *mut c_void {
        self.saved[j]
            .as_ref()
            .map_or(std::ptr::null_mut(), |s| s.ptr)
    }

    pub fn owner_and_state(&self, j: usize) -> Option<(u64, S)> {
        self.saved[j].as_ref().map(|s| (s.owner, s.state.clone()))
    }

    /// A successful get-FMU-state into slot `j` by instance `owner` (of `model`): an overwritten
    /// state stays where it was and is that instance's own.
    pub fn got(
        &mut self,
        j: usize,
        ptr: *mut c_void,
        (model, owner): (usize, u64),
        state: S,
    ) -> Result<(), TestCaseError> {
        if let Some(old) = &self.saved[j] {
            check!(old.ptr == ptr, "an overwritten FMU state moved");
            check!(
                old.owner == owner,
                "a state of another instance was overwritten"
            );
        }
        self.saved[j] = Some(Saved {
            ptr,
            model,
            owner,
            state,
            from: None,
        });
        Ok(())
    }

    /// A successful size query on slot `j` by instance `owner`: the state is its own and of a
    /// sane size.
    pub fn sized(&self, j: usize, owner: Option<u64>, size: usize) -> Result<(), TestCaseError> {
        let saved = self.saved[j].as_ref().unwrap();
        check!(
            Some(saved.owner) == owner,
            "sized a state of another instance"
        );
        check!(size < 1 << 20, "a state of {size} bytes");
        Ok(())
    }

    /// Slot `j` serialised into `bytes`: the same bytes it was deserialised from, if it was;
    /// kept in the pool (up to eight blobs).
    pub fn serialized(&mut self, j: usize, bytes: Vec<u8>) -> Result<(), TestCaseError> {
        let saved = self.saved[j].as_ref().unwrap();
        if let Some(from) = &saved.from {
            check!(
                *from == bytes,
                "deserialise then serialise changed the blob"
            );
        }
        if self.blobs.len() < 8 {
            let (model, state) = (saved.model, saved.state.clone());
            self.blobs.push(Blob {
                bytes,
                model,
                state,
            });
        }
        Ok(())
    }

    /// Blob `i` (modulo the pool), damaged by `damage`; and whether it is still an intact blob
    /// of its model. None while the pool is empty.
    pub fn pick(&self, i: usize, damage: Option<&Mutation>) -> Option<(Blob<S>, bool)> {
        let b = self.blobs.get(i % self.blobs.len().max(1))?;
        let mut bytes = b.bytes.clone();
        if let Some(m) = damage {
            let seeds: Vec<(String, Vec<u8>)> = self
                .blobs
                .iter()
                .map(|b| (String::new(), b.bytes.clone()))
                .collect();
            mutate(&mut bytes, m, &seeds);
        }
        let intact = self
            .blobs
            .iter()
            .any(|o| o.model == b.model && o.bytes == bytes);
        let blob = Blob {
            bytes,
            model: b.model,
            state: b.state.clone(),
        };
        Some((blob, intact))
    }

    /// What a deserialise call into instance `owner` of `target` returned: only an intact blob
    /// of the same FMU is accepted (it then fills slot `j`; the state it displaces stays its
    /// owner's, freed with it), and an intact one is refused only where the call is illegal.
    pub fn deserialized(
        &mut self,
        j: usize,
        ok: bool,
        ptr: *mut c_void,
        (blob, intact): (Blob<S>, bool),
        (target, owner): (usize, u64),
        allowed: bool,
    ) -> Result<(), TestCaseError> {
        if ok {
            check!(
                intact && target == blob.model,
                "a damaged or foreign blob was accepted"
            );
            self.saved[j] = Some(Saved {
                ptr,
                model: blob.model,
                owner,
                state: blob.state,
                from: Some(blob.bytes),
            });
        } else {
            check!(ptr.is_null(), "a refused blob still produced a state");
            check!(
                !(allowed && intact && target == blob.model),
                "an intact blob of the same FMU was refused"
            );
        }
        Ok(())
    }

    /// Instance `owner` was freed, and its states with it: they leave the pool.
    pub fn forget_owner(&mut self, owner: u64) {
        for slot in &mut self.saved {
            if slot.as_ref().is_some_and(|s| s.owner == owner) {
                *slot = None;
            }
        }
    }
}
