//! Instances on many threads at once: 8 threads × 50 closed loops (plant + controller, each
//! with its own parameters) give bit for bit what the same loops give one after another, and a
//! stress loop of more than 10⁶ FMI calls (get/set, steps, state save/restore, serialisation,
//! instantiate/free, the global functions) shows no cross-talk between instances.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use crate::support;

use std::ffi::CStr;
use std::sync::Barrier;

use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::models::{controller, robot};
use support::host::Host;

const THREADS: usize = 8;
const LOOPS_PER_THREAD: usize = 50;
const H: f64 = 1e-3;
const STEPS: usize = 2000; // 2 s of simulated time per loop

const PLANT_OUT: [u32; 4] = [robot::THETA, robot::PHI, robot::THETA_DOT, robot::PHI_DOT];
const CTRL_IN: [u32; 4] = [
    controller::THETA,
    controller::PHI,
    controller::THETA_DOT,
    controller::PHI_DOT,
];
const CTRL_OUT: [u32; 4] = [
    controller::U_F1,
    controller::U_F2,
    controller::E1_1,
    controller::E1_1 + 1,
];
const PLANT_IN: [u32; 2] = [robot::U_F1, robot::U_F2];

fn ok(s: fmi2Status, h: &Host) {
    assert_eq!(s, fmi2OK, "{}: {:?}", h.name, h.records());
}

/// 64-bit FNV-1a over the bit patterns of every value a loop produced.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
struct Digest(u64);

impl Digest {
    fn new() -> Self {
        Self(0xCBF2_9CE4_8422_2325)
    }
    fn add(&mut self, xs: &[f64]) {
        for x in xs {
            for b in x.to_bits().to_le_bytes() {
                self.0 = (self.0 ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3);
            }
        }
    }
}

/// Closed loop number `k`: initial angles, algorithm and a gain depend on k (θ₀ alone is
/// distinct for every loop), so no two of the 400 loops compute the same numbers.
struct ClosedLoop {
    plant: Host,
    ctrl: Host,
    digest: Digest,
}

impl ClosedLoop {
    fn new(k: usize) -> Self {
        let plant = Host::new(&robot::DESCRIPTION, &format!("plant {k}"));
        let ctrl = Host::new(&controller::DESCRIPTION, &format!("controller {k}"));
        let theta0 = 1e-4 * k as f64 - 0.02; // distinct for every k < 1400
        let phi0 = 0.0005 * (k % 60) as f64;
        ok(
            plant.set_real(&[plant.vr("theta0"), plant.vr("phi0")], &[theta0, phi0]),
            &plant,
        );
        ok(
            ctrl.set_integer(&[ctrl.vr("algorithm")], &[1 + (k % 3) as i32]),
            &ctrl,
        );
        ok(
            ctrl.set_real(&[ctrl.vr("K2_1")], &[8.0 + (k % 7) as f64]),
            &ctrl,
        );
        for h in [&plant, &ctrl] {
            ok(
                fmi2SetupExperiment(h.c, 0, 0.0, 0.0, 1, STEPS as f64 * H),
                h,
            );
            ok(fmi2EnterInitializationMode(h.c), h);
            ok(fmi2ExitInitializationMode(h.c), h);
        }
        Self {
            plant,
            ctrl,
            digest: Digest::new(),
        }
    }

    /// Exchange at sample k, then (except at the end) step both FMUs over [kH, (k+1)H).
    fn sample_and_step(&mut self, k: usize) {
        let (mut x, mut y) = ([0.0; 4], [0.0; 4]);
        ok(self.plant.get_real(&PLANT_OUT, &mut x), &self.plant);
        ok(self.ctrl.set_real(&CTRL_IN, &x), &self.ctrl);
        ok(self.ctrl.get_real(&CTRL_OUT, &mut y), &self.ctrl);
        ok(self.plant.set_real(&PLANT_IN, &y[..2]), &self.plant);
        self.digest.add(&x);
        self.digest.add(&y);
        if k < STEPS {
            let t = k as f64 * H;
            ok(fmi2DoStep(self.plant.c, t, H, 1), &self.plant);
            ok(fmi2DoStep(self.ctrl.c, t, H, 1), &self.ctrl);
        }
    }

    fn finish(self) -> Digest {
        // Nothing but the loop's own traffic: no message at all reached either logger.
        assert!(self.plant.records().is_empty() && self.ctrl.records().is_empty());
        self.digest
    }
}

#[test]
fn concurrent_closed_loops_are_bit_identical_to_sequential_ones() {
    let n = THREADS * LOOPS_PER_THREAD;
    let sequential: Vec<Digest> = (0..n)
        .map(|k| {
            let mut l = ClosedLoop::new(k);
            (0..=STEPS).for_each(|s| l.sample_and_step(s));
            l.finish()
        })
        .collect();

    // Each thread keeps its 50 loops alive at once and steps them round-robin, so the 800
    // instances are all live and interleaved across the threads.
    let barrier = Barrier::new(THREADS);
    let concurrent: Vec<Digest> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|t| {
                let barrier = &barrier;
                scope.spawn(move || {
                    let mut loops: Vec<ClosedLoop> = (0..LOOPS_PER_THREAD)
                        .map(|i| ClosedLoop::new(t * LOOPS_PER_THREAD + i))
                        .collect();
                    barrier.wait();
                    for s in 0..=STEPS {
                        loops.iter_mut().for_each(|l| l.sample_and_step(s));
                    }
                    loops
                        .into_iter()
                        .map(ClosedLoop::finish)
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });

    assert_eq!(concurrent, sequential);
    let mut distinct = sequential.clone();
    distinct.sort_by_key(|d| d.0);
    distinct.dedup();
    assert_eq!(distinct.len(), n, "every loop must compute its own numbers");
}

/// One thread's share of the stress loop; returns its digest and the FMI calls it made.
fn stress(t: usize, iterations: usize) -> (Digest, u64) {
    let mut calls = 0u64;
    let l = ClosedLoop::new(1000 + t);
    let mut digest = Digest::new();
    let h = 1e-4;
    let mut time = 0.0;
    // A thread-specific input: another thread's value showing up here would be cross-talk.
    let tag = t as f64 * 0.25 + 0.125;
    for i in 0..iterations {
        let (mut x, mut y) = ([0.0; 4], [0.0; 4]);
        ok(l.plant.get_real(&PLANT_OUT, &mut x), &l.plant);
        ok(l.ctrl.set_real(&CTRL_IN, &x), &l.ctrl);
        ok(l.ctrl.get_real(&CTRL_OUT, &mut y), &l.ctrl);
        ok(l.plant.set_real(&PLANT_IN, &[y[0], y[1] + tag]), &l.plant);
        let mut back = [0.0; 2];
        ok(l.plant.get_real(&PLANT_IN, &mut back), &l.plant);
        assert_eq!(back, [y[0], y[1] + tag], "thread {t} reads its own inputs");
        // SAFETY: static NUL-terminated strings.
        unsafe {
            assert_eq!(CStr::from_ptr(fmi2GetVersion()), c"2.0");
            assert_eq!(CStr::from_ptr(fmi2GetTypesPlatform()), c"default");
        }
        calls += 7;
        digest.add(&x);
        digest.add(&y);

        if i % 64 == 0 {
            // Save, run ahead, restore, run again: the two branches agree bit for bit.
            let mut st: fmi2FMUstate = std::ptr::null_mut();
            // SAFETY: a fresh slot, freed below.
            ok(unsafe { fmi2GetFMUstate(l.plant.c, &mut st) }, &l.plant);
            let mut branch = [[0.0; 4]; 2];
            for b in &mut branch {
                for k in 0..3 {
                    ok(fmi2DoStep(l.plant.c, time + k as f64 * h, h, 0), &l.plant);
                }
                ok(l.plant.get_real(&PLANT_OUT, b), &l.plant);
                // SAFETY: our live state.
                ok(unsafe { fmi2SetFMUstate(l.plant.c, st) }, &l.plant);
            }
            assert_eq!(branch[0].map(f64::to_bits), branch[1].map(f64::to_bits));
            // SAFETY: our live state, freed once.
            ok(unsafe { fmi2FreeFMUstate(l.plant.c, &mut st) }, &l.plant);
            calls += 12;
        }
        if i % 256 == 0 {
            // Through bytes into a second instance of its own, which must agree.
            let bytes = l.ctrl.serialize().unwrap();
            let twin = Host::new(&controller::DESCRIPTION, &format!("twin {t}.{i}"));
            let (s, mut st) = twin.deserialize(&bytes);
            ok(s, &twin);
            // SAFETY: a live state from twin's deserialisation.
            ok(unsafe { fmi2SetFMUstate(twin.c, st) }, &twin);
            ok(unsafe { fmi2FreeFMUstate(twin.c, &mut st) }, &twin);
            let mut a = [0.0; 4];
            ok(twin.get_real(&CTRL_OUT, &mut a), &twin);
            let mut b = [0.0; 4];
            ok(l.ctrl.get_real(&CTRL_OUT, &mut b), &l.ctrl);
            assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
            // An error of this instance is logged to it alone, under its own name.
            let mut x = 0.0;
            // SAFETY: one element each.
            let s = unsafe { fmi2GetReal(twin.c, &99_999, 1, &mut x) };
            assert_eq!(s, fmi2Error);
            let r = twin.records();
            assert_eq!(r.len(), 1, "{r:?}");
            assert_eq!(r[0].name, format!("twin {t}.{i}"));
            calls += 4 + 6 + 1 + 1; // serialize; twin instantiate..free; a get; the error
        }
        ok(fmi2DoStep(l.plant.c, time, h, 1), &l.plant);
        ok(fmi2DoStep(l.ctrl.c, time, h, 1), &l.ctrl);
        calls += 2;
        time += h;
    }
    assert!(
        l.plant.records().is_empty() && l.ctrl.records().is_empty(),
        "thread {t}: messages of other instances arrived here"
    );
    (digest, calls)
}

#[test]
fn stress_loop_of_a_million_calls_shares_nothing() {
    const ITERATIONS: usize = 16_000;
    let barrier = Barrier::new(THREADS);
    let concurrent: Vec<(Digest, u64)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|t| {
                let barrier = &barrier;
                scope.spawn(move || {
                    barrier.wait();
                    stress(t, ITERATIONS)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let calls: u64 = concurrent.iter().map(|c| c.1).sum();
    assert!(calls >= 1_000_000, "only {calls} FMI calls");
    eprintln!("stress loop: {calls} FMI calls on {THREADS} threads");
    // The same work on one thread gives the same numbers: nothing leaked between threads.
    for (t, (digest, _)) in concurrent.iter().enumerate() {
        assert_eq!(stress(t, ITERATIONS).0, *digest, "thread {t}");
    }
}

#[test]
fn instantiate_and_free_race_on_many_threads() {
    // Instantiate/free storms with distinct names: each instance logs under its own name only
    // (the GUID lookup and the logger's strings are per call, no global cache).
    std::thread::scope(|scope| {
        for t in 0..THREADS {
            scope.spawn(move || {
                for i in 0..2000 {
                    let desc = if (t + i) % 2 == 0 {
                        &robot::DESCRIPTION
                    } else {
                        &controller::DESCRIPTION
                    };
                    let name = format!("storm {t}/{i}");
                    let h = Host::new(desc, &name);
                    let c = c"nonsense";
                    // SAFETY: one valid category string.
                    let s = unsafe { fmi2SetDebugLogging(h.c, 1, 1, &c.as_ptr()) };
                    assert_eq!(s, fmi2Error);
                    let r = h.records();
                    assert_eq!(r.len(), 1);
                    assert_eq!(r[0].name, name);
                }
            });
        }
    });
}
