//! The plant computes its diagnostics (u, d, xi, F_b) only when one is read: a read of the
//! joint state alone leaves them pending, and a later read still gets the current values.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use crate::support::fmi;

use crf::models::robot::*;

const DIAGNOSTICS: [u32; 8] = [U1, U2, D1, D2, XI1, XI2, F_B1, F_B2];
const STATE: [u32; 4] = [THETA, PHI, THETA_DOT, PHI_DOT];

#[test]
fn diagnostics_read_after_the_state_are_current() {
    let (a, b) = (fmi::Fmu::new(&DESCRIPTION), fmi::Fmu::new(&DESCRIPTION));
    let mut previous = [0.0; 8];
    let mut t = 0.0;
    for f in [&a, &b] {
        f.init(None);
        f.set_many(&[U_F1, U_F2], &[3.0, 1.0]);
    }
    for k in 0..50 {
        for f in [&a, &b] {
            assert_eq!(f.step(t, 1e-3), 0);
        }
        t += 1e-3;
        // a: the state first (the closed loop's read), then the diagnostics; b: all at once.
        let (mut xa, mut da) = ([0.0; 4], [0.0; 8]);
        a.get_many(&STATE, &mut xa);
        a.get_many(&DIAGNOSTICS, &mut da);
        let mut all = [0.0; 12];
        b.get_many(&[STATE.as_slice(), &DIAGNOSTICS].concat(), &mut all);
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&xa), bits(&all[..4]), "step {k}: state");
        assert_eq!(bits(&da), bits(&all[4..]), "step {k}: diagnostics");
        assert_ne!(
            da, previous,
            "step {k}: the diagnostics moved on with the step"
        );
        previous = da;
    }
}
