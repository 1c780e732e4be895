//! Controller pieces against independently computed values (docs/equations.md §3-§8, §11, §12).

use crf::control::aftc::{PsiForm, virtual_control};
use crf::control::funnel::FunnelParams;
use crf::control::reference::{RefPoint, ReferenceParams};
use crf::control::{Afftc, AfftcParams, Aftc, AftcParams, Controller, Pid, PidParams};
use crf::robot::{Dynamics, RobotParams};
use nalgebra::Vector2;

/// A smooth test trajectory q(t) near the reference, with its exact derivative.
fn test_state(t: f64) -> (Vector2<f64>, Vector2<f64>) {
    let r = ReferenceParams::default().at(t);
    let off = Vector2::new(0.01 * (3.0 * t).sin(), -0.02 * (2.0 * t).cos());
    let off_dot = Vector2::new(0.03 * (3.0 * t).cos(), 0.04 * (2.0 * t).sin());
    (r.q + off, r.q_dot + off_dot)
}

#[test]
fn eta1_dot_is_the_time_derivative_of_eta1() {
    let f = FunnelParams::default();
    let reference = ReferenceParams::default();
    let eta = |t: f64| {
        let (q, qd) = test_state(t);
        let r = reference.at(t);
        virtual_control(&f.at(t), &[5.0, 5.0], 0.5, &(q - r.q), &(qd - r.q_dot), &r)
    };
    let h = 1e-6;
    for t in [0.05, 0.4, 1.5, 7.0, 33.0] {
        let fd = (eta(t + h).0 - eta(t - h).0) / (2.0 * h);
        let (_, analytic) = eta(t);
        assert!(
            (fd - analytic).norm() < 1e-6,
            "t {t}: fd {fd} vs {analytic}"
        );
    }
}

#[test]
fn first_aftc_sample_is_the_control_law_written_out() {
    // At the first sample Ŵ = 0 and δ̂ = 0, so (28) reduces to −λe₁ − K₂e₂ + C₀η₁ + G₀ + M₀η̇₁.
    let bounds = FunnelParams::default();
    let nominal = RobotParams::default();
    let mut aftc = Aftc::new(&AftcParams::default(), &bounds, &nominal);
    let t = 0.7;
    let (q, qd) = test_state(t);
    let r = ReferenceParams::default().at(t);
    let u = aftc.sample(t, &q, &qd, &r);

    let f = bounds.at(t);
    let e1 = q - r.q;
    let (eta1, eta1_dot) = virtual_control(&f, &[5.0, 5.0], 0.5, &e1, &(qd - r.q_dot), &r);
    let e2 = qd - eta1;
    let mut expected = Vector2::zeros();
    let m = Dynamics::new(&nominal, 1.0).terms(q[0], q[1]);
    for i in 0..2 {
        let k = if e1[i] > 0.0 { f.c.k[i] } else { f.b.k[i] };
        let lambda = 1.0 / (k * k - e1[i] * e1[i]); // (24), first form
        expected[i] = -lambda * e1[i] - 10.0 * e2[i];
    }
    expected += m.coriolis(&qd) * eta1 + m.gravity() + m.mass() * eta1_dot;
    assert!(
        (u - expected).norm() < 1e-12 * expected.norm(),
        "{u} vs {expected}"
    );
    let s = aftc.signals();
    assert_eq!(s.delta_hat, Vector2::zeros());
    assert_eq!(s.w_hat_phi, Vector2::zeros());
    assert!(s.bound_ok);
}

#[test]
fn sampling_twice_does_not_change_the_adaptive_state() {
    let mut aftc = Aftc::new(
        &AftcParams::default(),
        &FunnelParams::default(),
        &RobotParams::default(),
    );
    let r = ReferenceParams::default().at(0.0);
    let (q, qd) = test_state(0.0);
    aftc.sample(0.0, &(q * 2.0), &qd, &r);
    let u1 = aftc.sample(0.0, &q, &qd, &r);
    aftc.advance(1e-3).unwrap();
    let mut fresh = Aftc::new(
        &AftcParams::default(),
        &FunnelParams::default(),
        &RobotParams::default(),
    );
    let u2 = fresh.sample(0.0, &q, &qd, &r);
    fresh.advance(1e-3).unwrap();
    assert_eq!(u1, u2);
    assert_eq!(aftc.w_hat(), fresh.w_hat());
    assert!(aftc.advance(1e-3).is_err(), "advance needs a sample first");
}

/// A nominal plant with a constant disturbance: Δξ = 0, so only the observer acts on δ = d.
fn observer_run(psi: PsiForm, d: Vector2<f64>, seconds: f64) -> Vector2<f64> {
    let nominal = Dynamics::new(&RobotParams::default(), 1.0);
    let params = AftcParams {
        psi,
        adaptation: [0.0, 0.0], // FAT off: the DO alone must find d
        ..AftcParams::default()
    };
    let mut aftc = Aftc::new(&params, &FunnelParams::default(), &RobotParams::default());
    let reference = ReferenceParams::default();
    let (mut q, mut qd) = (Vector2::zeros(), Vector2::zeros());
    let h = 1e-4;
    let steps = (seconds / 1e-3) as usize;
    for k in 0..steps {
        let t = k as f64 * 1e-3;
        let u = aftc.sample(t, &q, &qd, &reference.at(t));
        for _ in 0..10 {
            // Explicit Euler on the nominal model is enough for this check.
            let m = nominal.terms(q[0], q[1]);
            let acc = m.solve(&(u - m.coriolis(&qd) * qd - m.gravity() - d));
            q += qd * h;
            qd += acc * h;
        }
        aftc.advance(1e-3).unwrap();
    }
    aftc.signals().delta_hat
}

#[test]
fn sign_corrected_observer_finds_a_constant_disturbance() {
    // Reading R2 (docs/equations.md §8): δ̃̇ = −ΛM₀⁻¹δ̃ is stable, so δ̂ → δ = d.
    let d = Vector2::new(0.8, -1.5);
    for psi in [PsiForm::P1, PsiForm::P3] {
        let est = observer_run(psi, d, 3.0);
        assert!((est - d).norm() < 0.02, "{psi:?}: δ̂ = {est}, d = {d}");
    }
}

#[test]
fn psi_readings_p1_and_p3() {
    let p1 = AftcParams::default();
    let p3 = AftcParams {
        psi: PsiForm::P3,
        ..p1
    };
    let e2 = Vector2::new(0.2, -0.5);
    let (v1, l1) = p1.psi(&e2);
    let (v3, l3) = p3.psi(&e2);
    assert!((v1[0] - (3.0 * 0.04 + 0.4)).abs() < 1e-15 && (v3[0] - v1[0]).abs() < 1e-15);
    assert!((v1[1] - (3.0 * 0.25 - 1.0)).abs() < 1e-15);
    assert!((v3[1] - (-3.0 * 0.25 - 1.0)).abs() < 1e-15);
    assert!(
        (l1[1] - (-1.0)).abs() < 1e-15,
        "P1 loses Λ > 0 below e2 = -1/3"
    );
    assert!((l3[1] - 5.0).abs() < 1e-15 && (l1[0] - l3[0]).abs() < 1e-15);
}

#[test]
fn pid_is_minus_kp_e_minus_kd_edot_minus_ki_integral() {
    let mut pid = Pid::new(&PidParams::default(), &FunnelParams::default());
    let r = RefPoint::default();
    let e = Vector2::new(0.1, -0.2);
    let ed = Vector2::new(0.3, 0.05);
    let u0 = pid.sample(0.0, &e, &ed, &r);
    assert_eq!(u0, -e * 10.0 - ed * 20.0);
    pid.advance(0.5).unwrap();
    let u1 = pid.sample(0.5, &e, &ed, &r);
    // Rectangle rule: ∫e = 0.5 e after one step.
    assert!((u1 - (-e * 10.0 - ed * 20.0 - e * 0.5 * 8.0)).norm() < 1e-15);
}

#[test]
fn pid_saturation_and_anti_windup() {
    let params = PidParams {
        saturate: true,
        limit: [1.0, 1.0],
        anti_windup: true,
        ..PidParams::default()
    };
    let mut pid = Pid::new(&params, &FunnelParams::default());
    let mut plain = Pid::new(
        &PidParams {
            anti_windup: false,
            ..params
        },
        &FunnelParams::default(),
    );
    let r = RefPoint::default();
    let e = Vector2::new(-0.5, 0.0); // u = +5 > limit, integrating −e pushes u further up
    for k in 0..100 {
        let t = k as f64 * 1e-2;
        let u = pid.sample(t, &e, &Vector2::zeros(), &r);
        assert_eq!(u[0], 1.0);
        pid.advance(1e-2).unwrap();
        plain.sample(t, &e, &Vector2::zeros(), &r);
        plain.advance(1e-2).unwrap();
    }
    // Once the error vanishes, the wound-up integral keeps the plain PID saturated.
    let zero = Vector2::zeros();
    let recovered = pid.sample(1.0, &zero, &zero, &r);
    let wound = plain.sample(1.0, &zero, &zero, &r);
    assert_eq!(recovered[0], 0.0);
    assert_eq!(wound[0], 1.0);
}

#[test]
fn afftc_barrier_and_fuzzy_terms_written_out() {
    let p = AfftcParams::default();
    let nominal = RobotParams::default();
    let mut c = Afftc::new(&p, &FunnelParams::default(), &nominal);
    let t = 2.0;
    let (q, qd) = test_state(t);
    let r = ReferenceParams::default().at(t);
    let u = c.sample(t, &q, &qd, &r);
    let e = q - r.q;
    let ed = qd - r.q_dot;
    let s = e * p.lambda_b + ed;
    let m = Dynamics::new(&nominal, 1.0).terms(q[0], q[1]);
    let mut acc = Vector2::zeros();
    for i in 0..2 {
        let arg = std::f64::consts::PI * s[i] / (2.0 * p.b[i]);
        let phi_m = 1.0 / (p.b[i] * arg.cos().powi(2));
        let eta_b = arg.tan();
        // θ̂ = 0 at the first sample, so the fuzzy term is zero.
        acc[i] = -p.k_c * s[i] - p.lambda_b * ed[i] + r.q_ddot[i] - p.c_a * phi_m * eta_b;
    }
    let expected = m.mass() * acc;
    assert!(
        (u - expected).norm() < 1e-12 * expected.norm().max(1.0),
        "{u} vs {expected}"
    );
    assert_eq!(c.signals().s, s);
    c.advance(1e-3).unwrap();
    // One adaptation step: θ̂ = T Γ_f ξ(s) s, so f̂ = T Γ_f s Σ ξ_l².
    c.sample(t, &q, &qd, &r);
    let xi = crf::control::fuzzy::strengths(s[0], p.b[0]);
    let expected_f = 1e-3 * p.gamma_f * s[0] * xi.dot(&xi);
    assert!((c.signals().fuzzy[0] - expected_f).abs() < 1e-15);
}

#[test]
fn a_restored_state_with_nan_is_rejected() {
    use crf::control::{ControlUnit, ControllerParams};
    use crf::snapshot::{Reader, Snapshot, Writer};
    let mut unit = ControlUnit::new(&ControllerParams::default()).unwrap();
    // A well-formed AFTC state (algorithm, Ŵ, ê₃, started, counters, reference) but one NaN.
    let mut w = Writer::new(9);
    w.u64(1);
    w.f64(f64::NAN);
    w.f64s(&[0.0; 25 + 2]);
    w.bool(true);
    for _ in 0..4 {
        w.u64(0);
    }
    w.bool(false);
    let blob = w.finish();
    let err = unit.load(&mut Reader::open(&blob, 9).unwrap()).unwrap_err();
    assert!(err.to_string().contains("non-finite"), "{err}");
    // The same layout with finite values loads.
    let mut w = Writer::new(9);
    w.u64(1);
    w.f64s(&[0.0; 26 + 2]);
    w.bool(true);
    for _ in 0..4 {
        w.u64(0);
    }
    w.bool(false);
    // The unit's own output-limit count and which joints were at the limit.
    w.u64(7);
    w.bool(false);
    w.bool(true);
    let blob = w.finish();
    unit.load(&mut Reader::open(&blob, 9).unwrap()).unwrap();
    assert_eq!(unit.counters().output_limited, 7);
    assert_eq!(unit.at_limit(), [false, true]);
}
