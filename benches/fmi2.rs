//! Cost of one closed-loop communication step through the FMI 2.0 exports (what a C master
//! pays): get the plant state, set it on the controller, get u_F, set it on the plant, step both.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

#[path = "../tests/support/fmi.rs"]
mod fmi;

fn closed_loop_step(c: &mut Criterion) {
    let mut l = fmi::Loop::new(1);
    let h = 1e-3;
    let mut t = 0.0;
    c.bench_function("fmi2 closed-loop step (plant + AFTC, 1 ms)", |b| {
        b.iter(|| {
            l.exchange();
            l.step(black_box(t), h);
            t += h;
        })
    });
}

criterion_group!(benches, closed_loop_step);
criterion_main!(benches);
