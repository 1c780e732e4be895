//! The plant's M, C, G against docs/model.md §5, §7 and against an independent Lagrangian built from
//! the kinematics (positions and disk rotations) by finite differences.

use crf::robot::faults::FaultParams;
use crf::robot::{Dynamics, Plant, PlantParams, RobotParams};
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

fn nominal() -> Dynamics {
    Dynamics::new(&RobotParams::default(), 1.0)
}

/// Deterministic pseudo-random states (no rand crate needed for six numbers).
fn states(n: usize) -> Vec<(Vector2<f64>, Vector2<f64>)> {
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let q = Vector2::new(-0.5 + 3.0 * next(), -3.0 + 6.0 * next());
            let qd = Vector2::new(-2.0 + 4.0 * next(), -2.0 + 4.0 * next());
            (q, qd)
        })
        .collect()
}

#[test]
fn matches_the_table_of_model_md() {
    // docs/model.md §5, force-equivalent, printed to 3-4 digits.
    let table = [
        (0.0, 0.0774, 0.0200, 0.0),
        (0.1, 0.0773, 0.0206, 0.255),
        (0.5, 0.0766, 0.0338, 1.318),
        (1.0, 0.0744, 0.0688, 2.887),
        (1.5, 0.0709, 0.1096, 4.913),
        (2.0, 0.0663, 0.1390, 7.529),
    ];
    let dyn0 = nominal();
    for (theta, m11, m22, g) in table {
        let t = dyn0.terms(theta, 0.3);
        assert!((t.m[0] - m11).abs() < 6e-5, "m11({theta}) = {}", t.m[0]);
        assert!((t.m[1] - m22).abs() < 6e-5, "m22({theta}) = {}", t.m[1]);
        assert!((t.g[0] - g).abs() < 6e-4, "G({theta}) = {}", t.g[0]);
        assert_eq!(t.g[1], 0.0, "upright robot: no gravity force on phi");
    }
    let k = dyn0.stiffness_at_straight();
    assert!((k - 2.55).abs() < 0.005, "stiffness at theta = 0: {k}");
}

// ---- an independent kinematic model: p(s) and R(s) written out with plain trigonometry ----

struct Lumped {
    nodes: Vec<(f64, f64, f64, f64)>, // s, m, I_a, I_z (generalised units)
    length: f64,
    r_norm: f64,
    eps: f64,
}

fn lumped(p: &RobotParams, mass_factor: f64) -> Lumped {
    let n = p.disks as usize;
    let rad = p.disk_diameter / 2.0;
    let area = std::f64::consts::PI * rad * rad;
    let rods = std::f64::consts::PI / 4.0
        * (p.primary_diameter.powi(2) + 3.0 * p.secondary_diameter.powi(2))
        * p.length
        * p.backbone_density;
    let nodes = (1..=n)
        .map(|j| {
            let h = if j == n {
                p.end_disk_thickness
            } else {
                p.spacer_thickness
            };
            let md = p.disk_density * area * h;
            let m = md + rods / n as f64 + if j == n { p.tip_mass } else { 0.0 };
            let ia = md * (3.0 * rad * rad + h * h) / 12.0;
            let iz = md * rad * rad / 2.0;
            let f = mass_factor;
            (j as f64 * p.length / n as f64, m * f, ia * f, iz * f)
        })
        .collect();
    Lumped {
        nodes,
        length: p.length,
        r_norm: p.r_norm,
        eps: p.epsilon_gen * mass_factor,
    }
}

fn position(s: f64, l: f64, q: &Vector2<f64>) -> Vector3<f64> {
    let beta = q[0] * s / l;
    if beta.abs() < 1e-9 {
        return Vector3::new(0.0, 0.0, s);
    }
    let rho = l / q[0]; // radius of curvature
    let planar = rho * (1.0 - beta.cos());
    Vector3::new(planar * q[1].cos(), planar * q[1].sin(), rho * beta.sin())
}

fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn ry(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

fn rotation(s: f64, l: f64, q: &Vector2<f64>) -> Matrix3<f64> {
    rz(q[1]) * ry(q[0] * s / l) * rz(-q[1])
}

/// M(q) from T = ½ Σ m|J_p q̇|² + ½ Σ (J_ω q̇)ᵀ diag(I_a, I_a, I_z) (J_ω q̇), body-frame ω.
fn mass_by_kinematics(model: &Lumped, q: &Vector2<f64>) -> Matrix2<f64> {
    let h = 1e-5;
    let mut m = Matrix2::identity() * model.eps;
    for &(s, mass, ia, iz) in &model.nodes {
        let mut jp = nalgebra::Matrix3x2::zeros();
        let mut jw = nalgebra::Matrix3x2::zeros();
        let r = rotation(s, model.length, q);
        for k in 0..2 {
            let mut dq = Vector2::zeros();
            dq[k] = h;
            let dp = (position(s, model.length, &(q + dq)) - position(s, model.length, &(q - dq)))
                / (2.0 * h);
            let dr = (rotation(s, model.length, &(q + dq)) - rotation(s, model.length, &(q - dq)))
                / (2.0 * h);
            let w = r.transpose() * dr; // skew: body angular velocity per unit q̇_k
            jp.set_column(k, &dp);
            jw.set_column(k, &Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]));
        }
        let inertia = Matrix3::from_diagonal(&Vector3::new(ia, ia, iz));
        m += jp.transpose() * jp * mass + jw.transpose() * inertia * jw;
    }
    m / model.r_norm
}

#[test]
fn mass_matrix_agrees_with_an_independent_lagrangian() {
    let p = RobotParams::default();
    for factor in [1.0, 1.2] {
        let dynamics = Dynamics::new(&p, factor);
        let model = lumped(&p, factor);
        for (q, _) in states(30) {
            let reference = mass_by_kinematics(&model, &q);
            let ours = dynamics.terms(q[0], q[1]).mass();
            let err = (ours - reference).abs().max() / reference.abs().max();
            assert!(
                err < 1e-7,
                "q = {q:?}: relative error {err:e}\n{ours}\n{reference}"
            );
        }
    }
}

#[test]
fn mass_matrix_is_spd_with_lambda_min_at_least_epsilon() {
    let dynamics = nominal();
    let eps = dynamics.epsilon();
    let mut lmin = f64::INFINITY;
    for i in 0..=3000 {
        let theta = -0.5 + 3.0 * i as f64 / 3000.0;
        for phi in [-2.0, 0.0, 1.0] {
            let m = dynamics.terms(theta, phi).mass();
            assert_eq!(m, m.transpose());
            let e = m.symmetric_eigenvalues();
            lmin = lmin.min(e.min());
            assert!(e.min() >= eps * (1.0 - 1e-12), "theta {theta}: {e}");
        }
    }
    assert!(
        (lmin - eps).abs() < 1e-9 * eps,
        "lambda_min {lmin} reached at theta = 0"
    );
}

#[test]
fn coriolis_vanishes_at_rest_and_m_dot_minus_2c_is_skew() {
    let dynamics = nominal();
    // Central differences: truncation ~h², round-off ~ε|M|/h; 1e-5 balances the two.
    let h = 1e-5;
    let mut worst = 0.0_f64;
    for (q, qd) in states(200) {
        let t = dynamics.terms(q[0], q[1]);
        assert_eq!(t.coriolis(&Vector2::zeros()), Matrix2::zeros());
        // Ṁ along q̇ by central differences of M(q).
        let plus = dynamics.terms(q[0] + h * qd[0], q[1] + h * qd[1]).mass();
        let minus = dynamics.terms(q[0] - h * qd[0], q[1] - h * qd[1]).mass();
        let m_dot = (plus - minus) / (2.0 * h);
        let n = m_dot - 2.0 * t.coriolis(&qd);
        let scale = m_dot.abs().max().max(1e-6);
        worst = worst.max((n + n.transpose()).abs().max() / scale);
        // Cq̇ helper equals the matrix product.
        let direct = t.coriolis(&qd) * qd;
        assert!((t.coriolis_times(&qd, &qd) - direct).norm() < 1e-15);
    }
    assert!(worst < 1e-6, "max |N + Nᵀ|/|Ṁ| = {worst:e}");
}

#[test]
fn coriolis_matches_christoffel_symbols_of_the_independent_mass_matrix() {
    let p = RobotParams::default();
    let model = lumped(&p, 1.0);
    let dynamics = nominal();
    let h = 1e-3;
    for (q, qd) in states(8) {
        // dM/dq_k of the kinematic mass matrix.
        let dm = |k: usize| {
            let mut dq = Vector2::zeros();
            dq[k] = h;
            (mass_by_kinematics(&model, &(q + dq)) - mass_by_kinematics(&model, &(q - dq)))
                / (2.0 * h)
        };
        let d = [dm(0), dm(1)];
        let mut c = Matrix2::zeros();
        for i in 0..2 {
            for j in 0..2 {
                for k in 0..2 {
                    c[(i, j)] += 0.5 * (d[k][(i, j)] + d[j][(i, k)] - d[i][(j, k)]) * qd[k];
                }
            }
        }
        let ours = dynamics.terms(q[0], q[1]).coriolis(&qd);
        let err = (ours - c).abs().max();
        assert!(
            err < 1e-5 * c.abs().max().max(1e-3),
            "q {q:?}: {ours} vs {c}"
        );
    }
}

#[test]
fn gravity_is_the_gradient_of_the_potential() {
    let mut p = RobotParams::default();
    let h = 1e-6;
    for gravity in [[0.0, 0.0, -9.81], [3.0, -4.0, -8.0]] {
        p.gravity = gravity;
        let dynamics = Dynamics::new(&p, 1.0);
        for (q, _) in states(50) {
            let g = dynamics.terms(q[0], q[1]).g;
            let du_dtheta = (dynamics.potential(q[0] + h, q[1])
                - dynamics.potential(q[0] - h, q[1]))
                / (2.0 * h);
            let du_dphi = (dynamics.potential(q[0], q[1] + h) - dynamics.potential(q[0], q[1] - h))
                / (2.0 * h);
            assert!(
                (g[0] - du_dtheta).abs() < 1e-7 * (1.0 + g[0].abs()),
                "{g:?} vs {du_dtheta}"
            );
            assert!(
                (g[1] - du_dphi).abs() < 1e-7 * (1.0 + g[1].abs()),
                "{g:?} vs {du_dphi}"
            );
        }
    }
}

#[test]
fn dm_dtheta_matches_finite_differences() {
    let dynamics = nominal();
    let h = 1e-6;
    for (q, _) in states(100) {
        let t = dynamics.terms(q[0], q[1]);
        for i in 0..2 {
            let fd = (dynamics.terms(q[0] + h, q[1]).m[i] - dynamics.terms(q[0] - h, q[1]).m[i])
                / (2.0 * h);
            assert!(
                (t.dm[i] - fd).abs() < 1e-7,
                "dm[{i}] at {q:?}: {} vs {fd}",
                t.dm[i]
            );
        }
    }
}

fn unforced_frictionless(q0: [f64; 2], q_dot0: [f64; 2], internal_step: f64) -> Plant {
    let mut params = PlantParams::default();
    params.friction.enabled = false;
    params.disturbance.enabled = false;
    params.faults = FaultParams {
        enabled: false,
        ..FaultParams::default()
    };
    params.q0 = q0;
    params.q_dot0 = q_dot0;
    params.internal_step = internal_step;
    Plant::new(params).unwrap()
}

#[test]
fn energy_is_conserved_by_the_free_plant() {
    // docs/model.md §7: 10 s of RK4; drift at round-off level at 0.1 ms and 1 ms internal steps.
    let cases = [
        ([1.0, 0.0], [0.5, 2.0], 1e-4, 1.507),
        ([0.3, 1.0], [-1.0, 3.0], 1e-4, 0.267),
        ([0.02, 0.0], [0.0, 1.0], 1e-4, 0.0105),
        ([1.0, 0.0], [0.5, 2.0], 1e-3, 1.507),
    ];
    for (q0, qd0, h, e_expected) in cases {
        let mut plant = unforced_frictionless(q0, qd0, h);
        let energy = |p: &Plant| p.true_dynamics().energy(&p.q(), &p.q_dot());
        let e0 = energy(&plant);
        // docs/model.md §7 gives E₀ for the nominal-mass robot; ours is the 1.2× true plant.
        let e0_nominal = plant.nominal_dynamics().energy(&q0.into(), &qd0.into());
        assert!(
            (e0_nominal - e_expected).abs() < 1e-3 * e_expected.max(1.0),
            "E0 {e0_nominal}"
        );
        let mut worst = 0.0_f64;
        for k in 0..10_000 {
            plant.step(k as f64 * 1e-3, 1e-3, Vector2::zeros());
            worst = worst.max((energy(&plant) - e0).abs() / e0);
        }
        assert!(
            worst < 1e-10,
            "q0 {q0:?}, h {h}: max |E - E0|/E0 = {worst:e}"
        );
        println!("q0 {q0:?} qd0 {qd0:?} h {h}: E0 = {e0:.4}, drift {worst:.2e}");
    }
}

#[test]
fn outside_the_table_the_disks_are_evaluated_exactly() {
    // docs/model.md §10: |θ| ≤ π from the fitted sums, beyond it (and NaN) the disk loop.
    let d = nominal();
    let bits = |t: crf::robot::Terms| [t.m, t.dm, t.g].map(|x| x.map(f64::to_bits));
    for theta in [
        std::f64::consts::PI.next_up(),
        -3.2,
        7.0,
        -12.0,
        100.0,
        f64::NAN,
    ] {
        assert_eq!(
            bits(d.terms(theta, 0.4)),
            bits(d.exact_terms(theta, 0.4)),
            "θ {theta}"
        );
    }
    // Inside, the table: close to the disk loop, but not the same computation.
    let (a, b) = (d.terms(1.3, 0.4), d.exact_terms(1.3, 0.4));
    assert_ne!(bits(a), bits(b));
    for (x, y) in [
        (a.m[0], b.m[0]),
        (a.m[1], b.m[1]),
        (a.dm[1], b.dm[1]),
        (a.g[0], b.g[0]),
    ] {
        assert!((x - y).abs() <= 1e-13 * y.abs(), "{x} vs {y}");
    }
}
