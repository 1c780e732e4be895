//! What the FMI 2.0 adapter adds to the core: each exported call a master makes in the closed
//! loop (fmi2SetReal, fmi2GetReal, fmi2DoStep on both FMUs, and the whole 1 ms step) beside the
//! core doing the same work without FMI (Plant::step, ControlUnit::sample + advance). Both sides
//! follow the same protocol as benches/c/fmi_overhead.c, so adapter overhead = FMI − core.
//!
//! `CRF_MEDIANS=1 cargo bench --bench fmi2` prints batch medians instead (see `medians`).
//! `CRF_IR=NAME:REPS cargo bench --bench fmi2` runs one loop REPS times, untimed, instead of
//! criterion: under callgrind, (Ir at 2·REPS − Ir at REPS) / REPS is instructions per call,
//! independent of the machine's load (benches/fmi_callgrind.sh). With `CRF_EXACT=1` the
//! models use the exact disk loop instead of the disk-sum table.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, criterion_group};
use nalgebra::Vector2;

use crf::control::{ControlUnit, ControllerParams};
use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::models::{controller, robot};
use crf::robot::{Plant, PlantParams};

// The FMI tests' host; the benchmark drives a part of it.
#[path = "../tests/support/fmi.rs"]
#[allow(dead_code)]
mod fmi;

const H: f64 = 1e-3;
const PLANT_U: [u32; 2] = [robot::U_F1, robot::U_F2];
const PLANT_X: [u32; 4] = [robot::THETA, robot::PHI, robot::THETA_DOT, robot::PHI_DOT];
const CTRL_X: [u32; 4] = [
    controller::THETA,
    controller::PHI,
    controller::THETA_DOT,
    controller::PHI_DOT,
];
const CTRL_U: [u32; 2] = [controller::U_F1, controller::U_F2];
/// The plant runs under a constant force and restarts after 50 s (as in benches/core.rs).
const PLANT_FORCE: [f64; 2] = [3.0, 1.0];
const PLANT_RUN: usize = 50_000;
/// The controller sees the initial state held and restarts after 0.2 s, inside the bounds.
const CTRL_RUN: usize = 200;
/// The closed loop runs the 60 s paper scenario, then restarts.
const LOOP_RUN: usize = 60_000;

fn set(c: fmi2Component, vrs: &[u32], x: &[f64]) {
    // SAFETY: slices of equal length.
    let s = unsafe { fmi2SetReal(c, vrs.as_ptr(), vrs.len(), x.as_ptr()) };
    assert_eq!(s, fmi2OK);
}

fn get(c: fmi2Component, vrs: &[u32], x: &mut [f64]) {
    // SAFETY: slices of equal length.
    let s = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr()) };
    assert_eq!(s, fmi2OK);
}

fn restart(f: &fmi::Fmu) {
    assert_eq!(fmi2Reset(f.c), fmi2OK);
    f.init(None);
}

/// A loop of `run` steps over a state `S` that restarts (untimed) when a run is over.
struct Runs<S> {
    state: S,
    run: usize,
    done: usize,
}

impl<S> Runs<S> {
    fn new(state: S, run: usize) -> Self {
        Self {
            state,
            run,
            done: 0,
        }
    }

    /// Times `iters` calls of `step(state, k)` (k: the step within the run).
    fn time(
        &mut self,
        iters: u64,
        restart: impl Fn(&mut S),
        step: impl Fn(&mut S, usize),
    ) -> Duration {
        let mut total = Duration::ZERO;
        let mut left = iters as usize;
        while left > 0 {
            if self.done == self.run {
                restart(&mut self.state);
                self.done = 0;
            }
            let n = left.min(self.run - self.done);
            let t0 = Instant::now();
            for k in self.done..self.done + n {
                step(&mut self.state, k);
            }
            total += t0.elapsed();
            self.done += n;
            left -= n;
        }
        total
    }
}

/// The benchmarked loops, each `(name, body)`: body(iters) runs and times `iters` repetitions.
type Body = Box<dyn FnMut(u64) -> Duration>;

fn calls() -> Vec<(&'static str, Body)> {
    let l = fmi::Loop::new(1);
    let (p, c) = (l.plant.c, l.ctrl.c);
    // The loop owns the instances; the bodies borrow their handles for the program's lifetime.
    let l: &'static fmi::Loop = Box::leak(Box::new(l));
    let per_call = |f: Box<dyn FnMut()>| -> Body {
        let mut f = f;
        Box::new(move |iters| {
            let t0 = Instant::now();
            for _ in 0..iters {
                f();
            }
            t0.elapsed()
        })
    };
    let mut v: Vec<(&'static str, Body)> = vec![
        (
            "plant fmi2SetReal (u_F, 2 values)",
            per_call(Box::new(move || set(p, &PLANT_U, black_box(&PLANT_FORCE)))),
        ),
        (
            "plant fmi2SetReal (1 value)",
            per_call(Box::new(move || set(p, &PLANT_U[..1], black_box(&[3.0])))),
        ),
        ("plant fmi2GetReal (state, 4 values)", {
            let mut x = [0.0; 4];
            per_call(Box::new(move || get(p, &PLANT_X, black_box(&mut x))))
        }),
        (
            "controller fmi2SetReal (state, 4 values)",
            per_call(Box::new(move || {
                set(c, &CTRL_X, black_box(&[1e-3, 0.0, 0.01, 0.1]))
            })),
        ),
        ("controller fmi2GetReal (u_F, 2 values)", {
            let mut u = [0.0; 2];
            get(c, &CTRL_U, &mut u); // outputs current: the timed gets are the adapter's
            per_call(Box::new(move || get(c, &CTRL_U, black_box(&mut u))))
        }),
    ];

    // fmi2DoStep and the core's own step, same force, same restarts.
    set(p, &PLANT_U, &PLANT_FORCE);
    let mut runs = Runs::new(l, PLANT_RUN);
    v.push((
        "plant fmi2DoStep (1 ms)",
        Box::new(move |iters| {
            runs.time(
                iters,
                |l| {
                    restart(&l.plant);
                    set(l.plant.c, &PLANT_U, &PLANT_FORCE);
                },
                |l, k| assert_eq!(fmi2DoStep(l.plant.c, k as f64 * H, H, 1), fmi2OK),
            )
        }),
    ));
    let mut runs = Runs::new(Plant::new(PlantParams::default()).unwrap(), PLANT_RUN);
    v.push((
        "core Plant::step (1 ms)",
        Box::new(move |iters| {
            let u = Vector2::from(PLANT_FORCE);
            runs.time(
                iters,
                |plant| plant.reset(),
                |plant, k| plant.step(black_box(k as f64 * H), H, black_box(u)),
            )
        }),
    ));

    let mut runs = Runs::new(l, CTRL_RUN);
    v.push((
        "controller fmi2DoStep (AFTC, 1 ms)",
        Box::new(move |iters| {
            runs.time(
                iters,
                |l| {
                    restart(&l.ctrl);
                    set(l.ctrl.c, &CTRL_X, &[0.0; 4]);
                },
                |l, k| assert_eq!(fmi2DoStep(l.ctrl.c, k as f64 * H, H, 1), fmi2OK),
            )
        }),
    ));
    let unit = ControlUnit::new(&ControllerParams::default()).unwrap();
    let mut runs = Runs::new(unit, CTRL_RUN);
    v.push((
        "core ControlUnit sample + advance (AFTC, 1 ms)",
        Box::new(move |iters| {
            let zero = Vector2::zeros();
            runs.time(
                iters,
                |unit| unit.reset(),
                |unit, k| {
                    black_box(unit.sample(black_box(k as f64 * H), &zero, &zero));
                    unit.advance(H).unwrap();
                },
            )
        }),
    ));

    // The whole 1 ms step: through the exports (tests/support Loop) and in the core alone, both
    // on the runner's clock (t += h).
    let mut runs = Runs::new((fmi::Loop::new(1), 0.0), LOOP_RUN);
    v.push((
        "closed loop step via FMI (plant + AFTC, 1 ms)",
        Box::new(move |iters| {
            runs.time(
                iters,
                |(l, t)| {
                    *l = fmi::Loop::new(1);
                    *t = 0.0;
                },
                |(l, t), _| {
                    l.exchange();
                    l.step(*t, H);
                    *t += H;
                },
            )
        }),
    ));
    let plant = Plant::new(PlantParams::default()).unwrap();
    let unit = ControlUnit::new(&ControllerParams::default()).unwrap();
    let mut runs = Runs::new((plant, unit, 0.0), LOOP_RUN);
    v.push((
        "core closed loop step (plant + AFTC, 1 ms)",
        Box::new(move |iters| {
            runs.time(
                iters,
                |(plant, unit, t)| {
                    plant.reset();
                    unit.reset();
                    *t = 0.0;
                },
                |(plant, unit, t), _| {
                    let u = unit.sample(*t, &plant.q(), &plant.q_dot());
                    unit.advance(H).unwrap();
                    plant.step(*t, H, u);
                    *t += H;
                },
            )
        }),
    ));
    v
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("fmi2");
    for (name, mut body) in calls() {
        group.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter_custom(&mut body)
        });
    }
    group.finish();
}

criterion_group!(benches, bench);

/// `CRF_MEDIANS=1`: the C harness's statistic instead of criterion's, for the same comparison
/// on a loaded machine: median and 99th percentile of the means of 1000 short batches (a
/// batch of 50-200 µs mostly runs between two preemptions; criterion's samples of tens of ms
/// include every other job's time slices).
fn medians() {
    for (name, mut body) in calls() {
        let batch = if name.contains("controller fmi2DoStep") || name.contains("ControlUnit") {
            200
        } else if name.contains("DoStep") || name.contains("step") {
            50
        } else {
            10_000
        };
        for _ in 0..20 {
            body(batch); // warm-up
        }
        let mut means: Vec<f64> = (0..1000)
            .map(|_| body(batch).as_secs_f64() * 1e9 / batch as f64)
            .collect();
        means.sort_by(f64::total_cmp);
        println!(
            "{name:<48} median {:9.2} ns   p99 {:9.2} ns   (1000 batches of {batch})",
            means[500], means[989]
        );
    }
}

fn main() {
    // CRF_EXACT=1: every Dynamics evaluates the disks exactly, without the table, for
    // instruction counts of both from one binary.
    crf::robot::table::set_exact(std::env::var("CRF_EXACT").is_ok_and(|v| v == "1"));
    if let Ok(spec) = std::env::var("CRF_IR") {
        let (name, reps) = spec.rsplit_once(':').expect("CRF_IR=NAME:REPS");
        let reps: u64 = reps.parse().expect("REPS is a number");
        let (_, mut body) = calls()
            .into_iter()
            .find(|(n, _)| *n == name)
            .unwrap_or_else(|| panic!("no benchmark named {name:?}"));
        black_box(body(reps));
        return;
    }
    if std::env::var_os("CRF_MEDIANS").is_some() {
        medians();
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
