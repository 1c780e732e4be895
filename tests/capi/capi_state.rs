//! State save and restore through the C API: continuing from a restored state is bit-identical,
//! buffers that are too small are reported with the size needed, and every kind of bad blob is
//! rejected without changing the handle.

use std::ffi::CStr;
use std::ptr::null_mut;

use crf::capi::CrfStatus::*;
use crf::capi::*;
use crf::control::Algorithm;

const T: f64 = 1e-3;

struct Loop {
    plant: *mut CrfPlant,
    controller: *mut CrfController,
}

impl Loop {
    fn new(algorithm: Algorithm) -> Self {
        unsafe {
            let mut pp = std::mem::MaybeUninit::uninit();
            let mut cp = std::mem::MaybeUninit::uninit();
            assert_eq!(crf_plant_default_params(pp.as_mut_ptr()), CRF_OK);
            assert_eq!(crf_controller_default_params(cp.as_mut_ptr()), CRF_OK);
            let mut cp = cp.assume_init();
            cp.algorithm = algorithm as i32;
            let (mut plant, mut controller) = (null_mut(), null_mut());
            assert_eq!(crf_plant_create(pp.as_ptr(), &mut plant), CRF_OK);
            assert_eq!(crf_controller_create(&cp, &mut controller), CRF_OK);
            Self { plant, controller }
        }
    }

    /// Samples k .. k + n in the order of `crf::sim::run`; returns the bits of every force and
    /// plant state.
    fn run(&mut self, k0: u64, n: u64) -> Vec<u64> {
        let mut bits = Vec::new();
        let mut x = CrfPlantState::default();
        let mut u = [0.0; 2];
        for k in k0..k0 + n {
            let t = k as f64 * T;
            unsafe {
                assert_eq!(crf_plant_state(self.plant, &mut x), CRF_OK);
                let s = crf_controller_sample(
                    self.controller,
                    t,
                    x.q.as_ptr(),
                    x.q_dot.as_ptr(),
                    u.as_mut_ptr(),
                    null_mut(),
                );
                assert_eq!(s, CRF_OK);
                assert_eq!(
                    crf_plant_step(self.plant, t, (k + 1) as f64 * T - t, u.as_ptr(), &mut x),
                    CRF_OK
                );
                assert_eq!(crf_controller_advance(self.controller, T), CRF_OK);
            }
            bits.extend(u.iter().chain(&x.q).chain(&x.q_dot).map(|v| v.to_bits()));
        }
        bits
    }

    fn save(&self) -> (Vec<u8>, Vec<u8>) {
        unsafe {
            (
                save(|b, n, w| crf_controller_save_state(self.controller, b, n, w)),
                save(|b, n, w| crf_plant_save_state(self.plant, b, n, w)),
            )
        }
    }

    fn load(&mut self, (c, p): &(Vec<u8>, Vec<u8>)) {
        unsafe {
            assert_eq!(
                crf_controller_load_state(self.controller, c.as_ptr(), c.len()),
                CRF_OK
            );
            assert_eq!(
                crf_plant_load_state(self.plant, p.as_ptr(), p.len()),
                CRF_OK
            );
        }
    }
}

impl Drop for Loop {
    fn drop(&mut self) {
        unsafe {
            crf_controller_free(self.controller);
            crf_plant_free(self.plant);
        }
    }
}

/// Asks for the size with a too-small buffer first, as a C caller without the size call would.
fn save(f: impl Fn(*mut u8, usize, *mut usize) -> CrfStatus) -> Vec<u8> {
    let mut one = [0u8; 1];
    let mut needed = 0usize;
    assert_eq!(
        f(one.as_mut_ptr(), 1, &mut needed),
        CRF_ERR_BUFFER_TOO_SMALL
    );
    let mut buf = vec![0u8; needed];
    let mut written = 0usize;
    assert_eq!(f(buf.as_mut_ptr(), buf.len(), &mut written), CRF_OK);
    assert_eq!(written, needed);
    buf
}

/// The frame of `blob` around another payload, with its length and checksum recomputed.
fn reseal(blob: &[u8], payload: &[u8]) -> Vec<u8> {
    let mut out = blob[..8].to_vec();
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    let crc = crf::snapshot::crc32(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

fn controller_message(c: *const CrfController) -> String {
    unsafe { CStr::from_ptr(crf_controller_last_error(c)) }
        .to_str()
        .unwrap()
        .to_owned()
}

#[test]
fn restored_state_continues_bit_identically_across_the_fault_onset() {
    for algorithm in [Algorithm::Aftc, Algorithm::Pid, Algorithm::Afftc] {
        let mut a = Loop::new(algorithm);
        a.run(0, 9_900);
        let saved = a.save();
        let first = a.run(9_900, 300); // through the onset at 10 s
        a.load(&saved);
        assert_eq!(a.run(9_900, 300), first, "{algorithm:?}: same handles");
        let mut b = Loop::new(algorithm);
        b.load(&saved);
        assert_eq!(b.run(9_900, 300), first, "{algorithm:?}: fresh handles");
        assert_eq!(a.save(), b.save());
    }
}

#[test]
fn size_query_and_buffer_too_small() {
    let l = Loop::new(Algorithm::Aftc);
    unsafe {
        let mut size = 0usize;
        assert_eq!(crf_controller_state_size(l.controller, &mut size), CRF_OK);
        let mut buf = vec![0xAAu8; size];
        let mut written = 0usize;
        let s = crf_controller_save_state(l.controller, buf.as_mut_ptr(), size - 1, &mut written);
        assert_eq!(s, CRF_ERR_BUFFER_TOO_SMALL);
        assert_eq!(written, size, "the size needed is reported");
        assert!(buf.iter().all(|b| *b == 0xAA), "nothing written");
        assert_eq!(
            controller_message(l.controller),
            format!(
                "the state needs {size} bytes, the buffer holds {}",
                size - 1
            )
        );
        let s = crf_controller_save_state(l.controller, buf.as_mut_ptr(), size, null_mut());
        assert_eq!(s, CRF_OK);
        assert_eq!(&buf[..4], b"CRFS");

        // An external reference is part of the state: 3 x 2 doubles more.
        let r = CrfReference {
            q: [0.1, 0.2],
            ..CrfReference::default()
        };
        assert_eq!(crf_controller_set_reference(l.controller, &r), CRF_OK);
        let mut with_ref = 0usize;
        assert_eq!(
            crf_controller_state_size(l.controller, &mut with_ref),
            CRF_OK
        );
        assert_eq!(with_ref, size + 48);
        assert_eq!(crf_controller_clear_reference(l.controller), CRF_OK);
        assert_eq!(
            crf_controller_state_size(l.controller, &mut with_ref),
            CRF_OK
        );
        assert_eq!(with_ref, size);
    }
}

#[test]
fn bad_blobs_are_rejected_and_change_nothing() {
    let mut l = Loop::new(Algorithm::Aftc);
    l.run(0, 50);
    let (c_blob, p_blob) = l.save();
    // Move on, so that loading any part of the old blobs would show.
    l.run(50, 50);
    let now = l.save();
    let pid = Loop::new(Algorithm::Pid);
    let (pid_blob, _) = pid.save();

    let mut flipped = c_blob.clone();
    flipped[30] ^= 0x10;
    let mut cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "garbage",
            b"definitely not a state blob".to_vec(),
            "bad magic",
        ),
        ("empty", Vec::new(), "too short"),
        (
            "truncated",
            c_blob[..c_blob.len() - 9].to_vec(),
            "payload bytes",
        ),
        ("flipped bit", flipped, "checksum mismatch"),
        ("plant blob", p_blob.clone(), "expected kind"),
        ("PID blob", pid_blob, "different algorithm"),
    ];
    let mut newer = c_blob.clone();
    newer[4] = 99; // format version
    cases.push(("newer format", newer, "format version 99"));
    // Validly sealed frames whose payload does not fit: the load gets past the frame check and
    // fails part-way, so the handle must be restored from its copy.
    let payload = &c_blob[16..c_blob.len() - 4];
    cases.push((
        "short payload",
        reseal(&c_blob, &payload[..payload.len() - 8]),
        "ends early",
    ));
    cases.push((
        "long payload",
        reseal(&c_blob, &[payload, &[0u8; 8]].concat()),
        "8 unexpected bytes",
    ));

    unsafe {
        for (what, blob, expect) in &cases {
            let s = crf_controller_load_state(l.controller, blob.as_ptr(), blob.len());
            assert_eq!(s, CRF_ERR_BAD_STATE, "{what}");
            let m = controller_message(l.controller);
            assert!(
                m.starts_with("bad state blob for a CrfController: ") && m.contains(expect),
                "{what}: {m}"
            );
        }
        assert_eq!(l.save().0, now.0, "the rejected blobs changed nothing");

        // A plant blob with a valid frame but a NaN inside is rejected by the plant.
        let mut nan = p_blob[..p_blob.len() - 4].to_vec();
        let at = 16 + 8; // first q entry after the header and t
        nan[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        let crc = crf::snapshot::crc32(&nan);
        nan.extend_from_slice(&crc.to_le_bytes());
        assert_eq!(
            crf_plant_load_state(l.plant, nan.as_ptr(), nan.len()),
            CRF_ERR_BAD_STATE
        );
        let m = CStr::from_ptr(crf_plant_last_error(l.plant))
            .to_str()
            .unwrap();
        assert!(m.ends_with("non-finite plant state"), "{m}");
        assert_eq!(l.save().1, now.1);
    }
}

#[test]
fn restore_discards_a_pending_sample() {
    let mut l = Loop::new(Algorithm::Aftc);
    let saved = l.save();
    let (q, mut u) = ([0.0; 2], [0.0; 2]);
    unsafe {
        let s = crf_controller_sample(
            l.controller,
            0.0,
            q.as_ptr(),
            q.as_ptr(),
            u.as_mut_ptr(),
            null_mut(),
        );
        assert_eq!(s, CRF_OK);
        l.load(&saved);
        assert_eq!(crf_controller_advance(l.controller, T), CRF_ERR_NOT_SAMPLED);
    }
}
