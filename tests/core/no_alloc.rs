//! The step path allocates nothing: a global allocator that counts this thread's allocations,
//! around controller samples, controller advances and plant steps.

use crf::control::{Algorithm, ControlUnit, ControllerParams};
use crf::robot::{Plant, PlantParams};
use nalgebra::Vector2;

use crate::support::counting_alloc::allocations;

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
    let before = allocations();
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
    let after = allocations();
    assert_eq!(after - before, 0, "allocations in the step path");
    std::hint::black_box(Vec::<u8>::with_capacity(8));
    assert!(
        allocations() > after,
        "the counter sees this thread's allocations"
    );
    assert!(plant.q().iter().all(|x| x.is_finite()));
}
