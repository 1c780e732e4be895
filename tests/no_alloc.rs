//! The step path allocates nothing: a counting global allocator around controller samples,
//! controller advances and plant steps (this test binary has only this test, so no other
//! thread allocates while it counts).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use crf::control::{Algorithm, ControlUnit, ControllerParams};
use crf::robot::{Plant, PlantParams};
use nalgebra::Vector2;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn controller_samples_and_plant_steps_allocate_nothing() {
    let mut plant = Plant::new(PlantParams::default()).unwrap();
    let mut units: Vec<ControlUnit> = Algorithm::ALL
        .iter()
        .map(|a| {
            ControlUnit::new(&ControllerParams {
                algorithm: *a,
                ..ControllerParams::default()
            })
            .unwrap()
        })
        .collect();
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    // Across the fault onset at 10 s, so both integration branches run.
    for k in 0..12_000 {
        let t = k as f64 * 1e-3;
        let (q, qd) = (plant.q(), plant.q_dot());
        let mut u = Vector2::zeros();
        for (i, unit) in units.iter_mut().enumerate() {
            let ui = unit.sample(t, &q, &qd);
            if i == 0 {
                u = ui;
            }
            unit.advance(1e-3).unwrap();
        }
        plant.step(t, 1e-3, u);
        std::hint::black_box(plant.outputs());
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations in the step path");
    assert!(plant.q().iter().all(|x| x.is_finite()));
}
