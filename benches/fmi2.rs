//! Cost of one closed-loop communication step through the FMI 2.0 exports (what a C master
//! pays): get the plant state, set it on the controller, get u_F, set it on the plant, step both.

use std::hint::black_box;

use crf::fmi2::exports::*;
use crf::fmus::{controller, robot};
use criterion::{Criterion, criterion_group, criterion_main};

#[path = "../tests/support/fmi.rs"]
mod fmi;

fn closed_loop_step(c: &mut Criterion) {
    let plant = fmi::Fmu::new(&robot::DESCRIPTION);
    let ctrl = fmi::Fmu::new(&controller::DESCRIPTION);
    plant.init(None);
    ctrl.init(None);
    let plant_out = [robot::THETA, robot::PHI, robot::THETA_DOT, robot::PHI_DOT];
    let ctrl_in = [
        controller::THETA,
        controller::PHI,
        controller::THETA_DOT,
        controller::PHI_DOT,
    ];
    let (mut x, mut u) = ([0.0; 4], [0.0; 2]);
    let h = 1e-3;
    let mut t = 0.0;
    c.bench_function("fmi2 closed-loop step (plant + AFTC, 1 ms)", |b| {
        b.iter(|| {
            // SAFETY: arrays of the stated lengths, live instances.
            unsafe {
                fmi2GetReal(plant.c, plant_out.as_ptr(), 4, x.as_mut_ptr());
                fmi2SetReal(ctrl.c, ctrl_in.as_ptr(), 4, x.as_ptr());
                fmi2GetReal(
                    ctrl.c,
                    [controller::U_F1, controller::U_F2].as_ptr(),
                    2,
                    u.as_mut_ptr(),
                );
                fmi2SetReal(plant.c, [robot::U_F1, robot::U_F2].as_ptr(), 2, u.as_ptr());
            }
            black_box(fmi2DoStep(plant.c, t, h, 1));
            black_box(fmi2DoStep(ctrl.c, t, h, 1));
            t += h;
        })
    });
}

criterion_group!(benches, closed_loop_step);
criterion_main!(benches);
