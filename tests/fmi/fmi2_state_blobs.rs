//! Serialised FMU states under damage, for both FMUs: every truncation, a bit flip at every byte,
//! a wrong format version, the other model's blob and a foreign GUID are rejected with fmi2Error
//! and leave the instance as it was; blobs damaged and then re-sealed with a valid checksum (what
//! a checksum cannot catch) are either rejected or give an instance that steps without a panic
//! and never reports a non-finite value with fmi2OK. fmi2SetFMUstate refuses the other FMU's
//! state object. (The round trip into a new process: tests/python/test_fmi_behaviour.py.)
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use crate::support;

use std::ptr::null_mut;

use crf::fmi::model::ModelDescription;
use crf::fmi::variables::VarType;
use crf::fmi2::exports::*;
use crf::fmi2::state::State;
use crf::fmi2::types::*;
use crf::models::{controller, robot};
use crf::snapshot::crc32;
use support::fmi::Fmu;
use support::fmi2_table::state_of;

const HEADER: usize = 16; // magic 4, version 2, kind 2, payload length 8 (src/snapshot.rs)
const TRAILER: usize = 4; // CRC-32

/// Drives an instance through 300 steps with changing inputs, so the blob holds a real state.
fn driven(desc: &'static ModelDescription) -> Fmu {
    let f = Fmu::new(desc);
    f.init(None);
    let inputs: Vec<&str> = desc
        .variables
        .iter()
        .filter(|v| v.causality == crf::fmi::variables::Causality::Input)
        .map(|v| v.name)
        .collect();
    for k in 0..300 {
        let t = k as f64 * 1e-3;
        for (i, name) in inputs.iter().enumerate() {
            assert_eq!(f.set(name, 0.01 * (t * 3.0 + i as f64).sin()), fmi2OK);
        }
        assert_eq!(f.step(t, 1e-3), fmi2OK);
    }
    f
}

fn blob_of(f: &Fmu) -> Vec<u8> {
    let mut s: fmi2FMUstate = null_mut();
    let mut n = 0;
    // SAFETY: live instance, sized buffer.
    unsafe {
        assert_eq!(fmi2GetFMUstate(f.c, &mut s), fmi2OK);
        assert_eq!(fmi2SerializedFMUstateSize(f.c, s, &mut n), fmi2OK);
        let mut b = vec![0u8; n];
        assert_eq!(
            fmi2SerializeFMUstate(f.c, s, b.as_mut_ptr() as *mut fmi2Byte, n),
            fmi2OK
        );
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s), fmi2OK);
        b
    }
}

/// DeSerialize `bytes` into `f`: the state object or the logged reason of the rejection.
fn deserialize(f: &Fmu, bytes: &[u8]) -> Result<fmi2FMUstate, String> {
    let mut s: fmi2FMUstate = null_mut();
    // SAFETY: live instance; `bytes` is readable for its length (a NULL pointer only if empty).
    let status = unsafe {
        fmi2DeSerializeFMUstate(f.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut s)
    };
    if status == fmi2OK {
        assert!(!s.is_null());
        Ok(s)
    } else {
        assert_eq!(status, fmi2Error, "{:?}", f.messages());
        assert!(s.is_null(), "no state object on rejection");
        Err(f.last_message())
    }
}

/// Rewrites the checksum so the frame is valid again.
fn reseal(b: &mut [u8]) {
    let body = b.len() - TRAILER;
    let crc = crc32(&b[..body]);
    b[body..].copy_from_slice(&crc.to_le_bytes());
}

fn real_outputs(desc: &ModelDescription) -> Vec<u32> {
    desc.variables
        .iter()
        .filter(|v| v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect()
}

/// The instance continues as the reference does (it lost nothing to the rejected blobs).
fn continues_like(f: &Fmu, reference: &Fmu, t0: f64) {
    let vrs = real_outputs(f.desc);
    let (mut a, mut b) = (vec![0.0; vrs.len()], vec![0.0; vrs.len()]);
    for k in 0..20 {
        let t = t0 + k as f64 * 1e-3;
        assert_eq!(f.step(t, 1e-3), fmi2OK);
        assert_eq!(reference.step(t, 1e-3), fmi2OK);
        f.get_many(&vrs, &mut a);
        reference.get_many(&vrs, &mut b);
        assert_eq!(
            a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            b.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }
}

fn damaged_blobs_are_rejected(desc: &'static ModelDescription) {
    let f = driven(desc);
    let reference = driven(desc);
    let blob = blob_of(&f);
    let name = desc.model_name;
    assert!(deserialize(&f, &blob).is_ok(), "{name}: the intact blob");

    for len in 0..blob.len() {
        let why = deserialize(&f, &blob[..len]).expect_err(&format!("{name}: {len} bytes"));
        assert!(why.contains("rejected FMU state"), "{name}: {len}: {why}");
    }
    for pos in 0..blob.len() {
        let bits: &[u8] = if pos % 61 == 0 {
            &[0, 1, 2, 3, 4, 5, 6, 7]
        } else {
            &[(pos % 8) as u8]
        };
        for bit in bits {
            let mut b = blob.clone();
            b[pos] ^= 1 << bit;
            let why = deserialize(&f, &b).expect_err(&format!("{name}: byte {pos} bit {bit}"));
            assert!(why.contains("rejected FMU state"), "{name}: {pos}: {why}");
        }
    }

    let mut newer = blob.clone();
    newer[4] = newer[4].wrapping_add(1);
    reseal(&mut newer);
    let why = deserialize(&f, &newer).unwrap_err();
    assert!(why.contains("format version"), "{name}: {why}");

    let mut foreign_guid = blob.clone();
    foreign_guid[HEADER] ^= 0x5A;
    reseal(&mut foreign_guid);
    let why = deserialize(&f, &foreign_guid).unwrap_err();
    assert!(why.contains("different GUID"), "{name}: {why}");

    let mut longer = blob[..blob.len() - TRAILER].to_vec();
    longer.extend_from_slice(&[0; 8]);
    let payload = (longer.len() - HEADER) as u64;
    longer[8..16].copy_from_slice(&payload.to_le_bytes());
    longer.extend_from_slice(&[0; TRAILER]);
    reseal(&mut longer);
    let why = deserialize(&f, &longer).unwrap_err();
    assert!(why.contains("unexpected bytes"), "{name}: {why}");

    // SAFETY: live instance.
    assert_eq!(unsafe { state_of(f.c) }, State::StepComplete, "{name}");
    continues_like(&f, &reference, 0.3);
}

#[test]
fn damaged_plant_blobs_are_rejected() {
    damaged_blobs_are_rejected(&robot::DESCRIPTION);
}

#[test]
fn damaged_controller_blobs_are_rejected() {
    damaged_blobs_are_rejected(&controller::DESCRIPTION);
}

#[test]
fn the_other_models_blob_and_state_object_are_rejected() {
    let plant = driven(&robot::DESCRIPTION);
    let ctrl = driven(&controller::DESCRIPTION);
    let plant_ref = driven(&robot::DESCRIPTION);
    let ctrl_ref = driven(&controller::DESCRIPTION);
    let plant_blob = blob_of(&plant);
    let ctrl_blob = blob_of(&ctrl);
    let why = deserialize(&ctrl, &plant_blob).unwrap_err();
    assert!(why.contains("kind"), "{why}");
    let why = deserialize(&plant, &ctrl_blob).unwrap_err();
    assert!(why.contains("kind"), "{why}");

    let mut ps: fmi2FMUstate = null_mut();
    let mut cs: fmi2FMUstate = null_mut();
    // SAFETY: live instances; the state objects are ours.
    unsafe {
        assert_eq!(fmi2GetFMUstate(plant.c, &mut ps), fmi2OK);
        assert_eq!(fmi2GetFMUstate(ctrl.c, &mut cs), fmi2OK);
        assert_eq!(fmi2SetFMUstate(ctrl.c, ps), fmi2Error);
        assert!(
            ctrl.last_message()
                .contains("is not an FMU state of this instance"),
            "{}",
            ctrl.last_message()
        );
        assert_eq!(fmi2SetFMUstate(plant.c, cs), fmi2Error);
        assert!(
            plant
                .last_message()
                .contains("is not an FMU state of this instance")
        );
        // Neither may serialise, size or overwrite the other's state either.
        let mut n = 0;
        assert_eq!(fmi2SerializedFMUstateSize(ctrl.c, ps, &mut n), fmi2Error);
        assert_eq!(fmi2GetFMUstate(ctrl.c, &mut ps), fmi2Error);
        assert_eq!(fmi2FreeFMUstate(ctrl.c, &mut ps), fmi2Error);
        assert!(
            !ps.is_null(),
            "the foreign state is not freed by the wrong FMU"
        );
        assert_eq!(fmi2FreeFMUstate(plant.c, &mut ps), fmi2OK);
        assert_eq!(fmi2FreeFMUstate(ctrl.c, &mut cs), fmi2OK);
    }
    // Refused arguments change nothing: both keep stepping exactly like untouched instances.
    continues_like(&plant, &plant_ref, 0.3);
    continues_like(&ctrl, &ctrl_ref, 0.3);
}

/// What a checksum cannot catch: each payload byte changed and the frame re-sealed. The blob
/// is then judged by its content: rejected, or restored into an instance that keeps to the
/// rules (no panic, no fmi2OK with a non-finite value).
fn resealed_damage_is_rejected_or_harmless(desc: &'static ModelDescription) -> (usize, usize) {
    let f = driven(desc);
    let blob = blob_of(&f);
    let vrs = real_outputs(desc);
    let (mut rejected, mut accepted) = (0, 0);
    for pos in HEADER..blob.len() - TRAILER {
        let mut b = blob.clone();
        b[pos] ^= 0x80 >> (pos % 8);
        reseal(&mut b);
        let g = Fmu::new(desc);
        match deserialize(&g, &b) {
            Err(why) => {
                assert!(why.contains("rejected FMU state"), "{pos}: {why}");
                rejected += 1;
            }
            Ok(mut s) => {
                accepted += 1;
                // SAFETY: our state object, live instance.
                unsafe {
                    assert_eq!(fmi2SetFMUstate(g.c, s), fmi2OK, "{pos}");
                    assert_eq!(fmi2FreeFMUstate(g.c, &mut s), fmi2OK);
                }
                // The restored time, if the restored state has one to tell (it may be any
                // state the byte now names).
                let mut t = 0.0;
                // SAFETY: live instance.
                let status = unsafe { fmi2GetRealStatus(g.c, fmi2LastSuccessfulTime, &mut t) };
                assert!(status == fmi2OK || status == fmi2Error, "{pos}: {status}");
                for _ in 0..3 {
                    let status = g.step(t, 1e-3);
                    assert!(status == fmi2OK || status == fmi2Error, "{pos}: {status}");
                    let mut out = vec![0.0; vrs.len()];
                    // SAFETY: sized buffers.
                    let got =
                        unsafe { fmi2GetReal(g.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
                    assert!(got == fmi2OK || got == fmi2Error, "{pos}: {got}");
                    if got == fmi2OK {
                        assert!(out.iter().all(|x| x.is_finite()), "{pos}: {out:?}");
                    }
                    t += 1e-3;
                }
                // SAFETY: live instance.
                assert_ne!(unsafe { state_of(g.c) }, State::Fatal, "{pos}: a panic");
            }
        }
    }
    (rejected, accepted)
}

#[test]
fn resealed_plant_blobs_are_rejected_or_harmless() {
    let (rejected, accepted) = resealed_damage_is_rejected_or_harmless(&robot::DESCRIPTION);
    assert!(rejected > 0 && accepted > 0, "{rejected} / {accepted}");
}

#[test]
fn resealed_controller_blobs_are_rejected_or_harmless() {
    let (rejected, accepted) = resealed_damage_is_rejected_or_harmless(&controller::DESCRIPTION);
    assert!(rejected > 0 && accepted > 0, "{rejected} / {accepted}");
}
