//! Cost of the C API's real-time calls next to the core calls they wrap: a controller sample
//! plus advance (two calls, and the one-call step) and a 1 ms plant step. Same inputs as
//! benches/core.rs. Needs `[[bench]] name = "capi" harness = false` in Cargo.toml; then
//! `cargo bench --bench capi`.

use std::hint::black_box;
use std::ptr::null_mut;

use crf::capi::CrfStatus::CRF_OK;
use crf::capi::*;
use crf::control::{Algorithm, ControlUnit, ControllerParams};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;

/// A state near the reference so the barrier stays in its normal range.
fn state(t: f64) -> ([f64; 2], [f64; 2]) {
    ([1.0 - (t * 0.0897_f64).cos() + 1e-3, 0.5], [0.01, 0.1])
}

fn new_controller(algorithm: Algorithm) -> *mut CrfController {
    unsafe {
        let mut p = std::mem::MaybeUninit::uninit();
        assert_eq!(crf_controller_default_params(p.as_mut_ptr()), CRF_OK);
        let mut p = p.assume_init();
        p.algorithm = algorithm as i32;
        let mut c = null_mut();
        assert_eq!(crf_controller_create(&p, &mut c), CRF_OK);
        c
    }
}

fn controller_sample(c: &mut Criterion) {
    let mut group = c.benchmark_group("controller sample+advance");
    for algorithm in Algorithm::ALL {
        let handle = new_controller(algorithm);
        let mut t = 0.0;
        let mut u = [0.0; 2];
        let mut d = CrfDiagnostics::default();
        group.bench_function(format!("capi {} (2 calls)", algorithm.name()), |b| {
            b.iter(|| unsafe {
                let (q, qd) = state(t);
                let s = crf_controller_sample(
                    handle,
                    black_box(t),
                    q.as_ptr(),
                    qd.as_ptr(),
                    u.as_mut_ptr(),
                    &mut d,
                );
                debug_assert_eq!(s, CRF_OK);
                crf_controller_advance(handle, 1e-3);
                t = (t + 1e-3) % 60.0;
                black_box(u)
            })
        });
        group.bench_function(format!("capi {} (step)", algorithm.name()), |b| {
            b.iter(|| unsafe {
                let (q, qd) = state(t);
                let s = crf_controller_step(
                    handle,
                    black_box(t),
                    q.as_ptr(),
                    qd.as_ptr(),
                    1e-3,
                    u.as_mut_ptr(),
                    &mut d,
                );
                debug_assert_eq!(s, CRF_OK);
                t = (t + 1e-3) % 60.0;
                black_box(u)
            })
        });
        unsafe { crf_controller_free(handle) };

        let params = ControllerParams {
            algorithm,
            ..ControllerParams::default()
        };
        let mut unit = ControlUnit::new(&params).unwrap();
        group.bench_function(format!("core {}", algorithm.name()), |b| {
            b.iter(|| {
                let (q, qd) = state(t);
                let u = unit.sample(black_box(t), &q.into(), &Vector2::from(qd));
                unit.advance(1e-3).unwrap();
                t = (t + 1e-3) % 60.0;
                black_box(u)
            })
        });
    }
    group.finish();
}

fn plant_step(c: &mut Criterion) {
    let plant = unsafe {
        let mut p = std::mem::MaybeUninit::uninit();
        assert_eq!(crf_plant_default_params(p.as_mut_ptr()), CRF_OK);
        let mut h = null_mut();
        assert_eq!(crf_plant_create(p.as_ptr(), &mut h), CRF_OK);
        h
    };
    let mut t = 0.0;
    let mut x = CrfPlantState::default();
    c.bench_function("capi plant 1 ms step", |b| {
        b.iter(|| unsafe {
            if t > 50.0 {
                crf_plant_reset(plant);
                t = 0.0;
            }
            let u = black_box([3.0, 1.0]);
            crf_plant_step(plant, black_box(t), 1e-3, u.as_ptr(), &mut x);
            t += 1e-3;
        })
    });
    unsafe { crf_plant_free(plant) };
}

criterion_group!(benches, controller_sample, plant_step);
criterion_main!(benches);
