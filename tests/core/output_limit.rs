//! The controller's output limit: one clamp after every law, counted, off on
//! request, validated; inside the range nothing changes, bit for bit.

use crf::control::{Algorithm, OutputLimit};
use crf::sim::{self, Row, Scenario, Summary};

fn run(s: &Scenario) -> (Summary, Vec<Row>) {
    let mut rows = Vec::with_capacity(60_001);
    let summary = sim::run(s, |r| rows.push(*r)).unwrap();
    (summary, rows)
}

fn paper(algorithm: Algorithm, limit: bool) -> Scenario {
    let mut s = Scenario::default();
    s.controller.algorithm = algorithm;
    s.controller.output_limit.enabled = limit;
    s
}

/// Every number of a row as bits (the controller's signals, the joint state, the plant's).
fn bits(r: &Row, with_command: bool) -> Vec<u64> {
    let c = &r.control;
    let mut v = vec![r.t];
    for x in [
        r.q,
        r.q_dot,
        c.q_d,
        c.q_d_dot,
        c.e1,
        c.k_b,
        c.k_c,
        c.mu,
        c.eta1,
        c.e2,
        c.w_hat_phi,
        c.delta_hat,
        c.s,
        c.fuzzy,
        c.u_f_raw,
        r.plant.u,
        r.plant.d,
        r.plant.friction,
    ] {
        v.extend(x.iter());
    }
    if with_command {
        v.extend(c.u_f.iter().chain(r.plant.xi.iter()));
    }
    let mut out: Vec<u64> = v.iter().map(|x| x.to_bits()).collect();
    out.push(u64::from(c.bound_ok));
    out
}

/// The paper scenario's AFTC and PID results from a controller without any output limit, the
/// exact disk loop and RK4 at 0.1 ms (`crf simulate --controller …`): rmse θ, rmse φ, peak |u_F|
/// θ, φ.
const BEFORE: [(Algorithm, [f64; 4]); 2] = [
    (
        Algorithm::Aftc,
        [
            0.0001610331705704894,
            0.0010332546684697153,
            10.887468979412123,
            11.707153986466547,
        ],
    ),
    (
        Algorithm::Pid,
        [
            0.10514325309129173,
            0.38214273306291974,
            9.443926565020305,
            10.71113650217308,
        ],
    ),
];

#[test]
fn the_paper_scenario_never_reaches_the_limit_with_aftc_or_pid_and_is_unchanged() {
    for (algorithm, before) in BEFORE {
        let (on, rows_on) = run(&paper(algorithm, true));
        let (off, rows_off) = run(&paper(algorithm, false));
        let r = &on.results;
        assert_eq!(r.samples_output_limited, 0, "{algorithm:?}");
        assert_eq!(r.samples_saturated, 0, "{algorithm:?}");
        assert!(r.peak_u_f.iter().all(|p| *p < 50.0), "{algorithm:?}");
        assert_eq!(r.peak_u_f, r.peak_u_f_raw);
        assert_eq!(rows_on.len(), rows_off.len());
        for (a, b) in rows_on.iter().zip(&rows_off) {
            assert_eq!(bits(a, true), bits(b, true), "{algorithm:?} at t = {}", a.t);
        }
        assert_eq!(on.results, off.results, "{algorithm:?}");
        // And what a controller without the limit gives: within 1e-12 of those figures (8.3e-13
        // measured), the difference being the plant's disk-sum table and RK6 at 1 ms against the
        // exact disk loop and RK4 at 0.1 ms (tests/plant_table.rs, tests/core/integrator.rs).
        for (k, want) in before.iter().enumerate() {
            let got = [r.rmse_theta, r.rmse_phi, r.peak_u_f[0], r.peak_u_f[1]][k];
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "{algorithm:?} [{k}]: {got}"
            );
        }
    }
}

#[test]
fn afftc_reaches_the_limit_in_the_paper_scenario_but_the_robot_moves_the_same() {
    // AFFTC chatters to ~3·10⁷ N on φ (2007 samples from 0.40 s); the plant always clamped that at
    // 50 N, so limiting the output at 50 N leaves the motion bit-identical and only changes the
    // number the controller hands over (and ξ, which is defined against that number).
    let (on, rows_on) = run(&paper(Algorithm::Afftc, true));
    let (off, rows_off) = run(&paper(Algorithm::Afftc, false));
    for (a, b) in rows_on.iter().zip(&rows_off) {
        assert_eq!(bits(a, false), bits(b, false), "t = {}", a.t);
        assert!(a.control.u_f.iter().all(|u| u.abs() <= 50.0), "t = {}", a.t);
    }
    let limited = rows_on
        .iter()
        .filter(|r| r.control.u_f != r.control.u_f_raw)
        .count() as u64;
    assert!(limited > 0);
    assert_eq!(on.results.samples_output_limited, limited);
    assert_eq!(on.results.peak_u_f[1], 50.0);
    assert!(on.results.peak_u_f_raw[1] > 1e6);
    assert_eq!(
        on.results.samples_saturated, 0,
        "the plant never saturates now"
    );
    assert_eq!(off.results.samples_output_limited, 0);
    assert_eq!(off.results.samples_saturated, limited);
    assert_eq!(off.results.peak_u_f, on.results.peak_u_f_raw);
}

/// The campaign's stuck-φ case (tools/crf-cli/tests/campaign.rs): AFTC leaves the funnel and commands far more
/// than 50 N.
fn stuck_phi(algorithm: Algorithm, limit: bool) -> Scenario {
    let mut s = Scenario {
        t_end: 20.0,
        ..paper(algorithm, limit)
    };
    let f = &mut s.plant.faults;
    f.stuck = true;
    f.stuck_joint = 2;
    f.stuck_start = 10.0;
    f.stuck_duration = 1.5;
    s
}

#[test]
fn a_scenario_beyond_the_limit_emits_at_most_the_limit_and_counts_it() {
    let (on, rows) = run(&stuck_phi(Algorithm::Aftc, true));
    for r in &rows {
        let c = &r.control;
        assert!(
            c.u_f.iter().all(|u| u.abs() <= 50.0),
            "u_F = {:?} at t = {}",
            c.u_f,
            r.t
        );
        for i in 0..2 {
            assert_eq!(c.u_f[i], c.u_f_raw[i].clamp(-50.0, 50.0));
        }
    }
    let r = &on.results;
    assert!(r.samples_output_limited > 0);
    assert!(r.peak_u_f_raw[1] > 50.0, "raw {:?}", r.peak_u_f_raw);
    assert_eq!(r.peak_u_f[1], 50.0);
    let (off, _) = run(&stuck_phi(Algorithm::Aftc, false));
    assert!(off.results.peak_u_f[1] > 50.0, "{:?}", off.results.peak_u_f);
    assert_eq!(off.results.samples_output_limited, 0);
    assert!(off.results.samples_saturated > 0);
}

#[test]
fn an_asymmetric_range_holds_for_every_algorithm() {
    for algorithm in Algorithm::ALL {
        let mut s = stuck_phi(algorithm, true);
        s.t_end = 12.0;
        s.controller.output_limit = OutputLimit {
            enabled: true,
            min: [-3.0, -2.0],
            max: [20.0, 1.5],
        };
        let (summary, rows) = run(&s);
        for r in &rows {
            let c = &r.control;
            for i in 0..2 {
                let (lo, hi) = (
                    s.controller.output_limit.min[i],
                    s.controller.output_limit.max[i],
                );
                assert_eq!(
                    c.u_f[i],
                    c.u_f_raw[i].clamp(lo, hi),
                    "{algorithm:?} t = {}",
                    r.t
                );
            }
        }
        assert!(summary.results.samples_output_limited > 0, "{algorithm:?}");
    }
}

fn error_of(text: &str) -> String {
    Scenario::from_toml(text).unwrap_err().to_string()
}

#[test]
fn the_range_is_validated_and_named_in_scenario_files() {
    for (text, field, why) in [
        (
            "min = [nan, -50.0]",
            "controller.output_limit.min[0]",
            "<= 0",
        ),
        (
            "min = [-50.0, 1.0]",
            "controller.output_limit.min[1]",
            "<= 0",
        ),
        (
            "max = [nan, 50.0]",
            "controller.output_limit.max[0]",
            ">= 0",
        ),
        (
            "max = [50.0, -1.0]",
            "controller.output_limit.max[1]",
            ">= 0",
        ),
        (
            "min = [0.0, -50.0]\nmax = [0.0, 50.0]",
            "controller.output_limit.max[0]",
            "above min[0]",
        ),
        ("maximum = [1.0, 1.0]", "maximum", "unknown field"),
    ] {
        let e = error_of(&format!("[controller.output_limit]\n{text}\n"));
        assert!(e.contains(field) && e.contains(why), "{text}: {e}");
    }
    // Off, and one-sided (inf), are accepted.
    let s = Scenario::from_toml("[controller.output_limit]\nenabled = false\n").unwrap();
    assert!(!s.controller.output_limit.enabled);
    let s = Scenario::from_toml("[controller.output_limit]\nmin = [-inf, -inf]\n").unwrap();
    assert_eq!(s.controller.output_limit.min, [f64::NEG_INFINITY; 2]);
    let round = Scenario::from_toml(&s.to_toml()).unwrap();
    assert_eq!(round, s);
}

mod capi {
    use crf::capi::CrfStatus::{self, *};
    use crf::capi::*;
    use crf::control::Algorithm;

    fn params() -> CrfControllerParams {
        let mut p = std::mem::MaybeUninit::uninit();
        assert_eq!(
            unsafe { crf_controller_default_params(p.as_mut_ptr()) },
            CRF_OK
        );
        unsafe { p.assume_init() }
    }

    fn create(p: &CrfControllerParams) -> Result<*mut CrfController, (CrfStatus, String)> {
        let mut c = std::ptr::null_mut();
        match unsafe { crf_controller_create(p, &mut c) } {
            CRF_OK => Ok(c),
            s => {
                let m = unsafe { std::ffi::CStr::from_ptr(crf_last_error()) };
                Err((s, m.to_str().unwrap().to_owned()))
            }
        }
    }

    #[test]
    fn the_c_api_limits_counts_and_validates() {
        let p = params();
        assert_eq!(p.output_limit.enabled, 1);
        assert_eq!(
            (p.output_limit.min, p.output_limit.max),
            ([-50.0; 2], [50.0; 2])
        );
        for (edit, field) in [
            (
                (|p: &mut CrfControllerParams| p.output_limit.min[0] = f64::NAN)
                    as fn(&mut CrfControllerParams),
                "controller.output_limit.min[0] = NaN",
            ),
            (
                |p| p.output_limit.max[1] = -1.0,
                "controller.output_limit.max[1] = -1",
            ),
            (
                |p| p.output_limit.enabled = 2,
                "controller.output_limit.enabled = 2",
            ),
        ] {
            let mut bad = params();
            edit(&mut bad);
            let (status, message) = create(&bad).unwrap_err();
            assert_eq!(status, CRF_ERR_INVALID_PARAMETER);
            assert!(message.contains(field), "{message}");
        }

        // PID at θ = 10 rad: −K_p θ = −100 N, emitted as −50 N.
        let mut pid = params();
        pid.algorithm = Algorithm::Pid as i32;
        for (enabled, emitted) in [(1, -50.0), (0, -100.0)] {
            pid.output_limit.enabled = enabled;
            let c = create(&pid).unwrap();
            let (q, q_dot) = ([10.0, 0.0], [0.0; 2]);
            let mut u = [0.0; 2];
            let mut d = CrfDiagnostics::default();
            let s = unsafe {
                crf_controller_step(
                    c,
                    0.0,
                    q.as_ptr(),
                    q_dot.as_ptr(),
                    1e-3,
                    u.as_mut_ptr(),
                    &mut d,
                )
            };
            assert_eq!(s, CRF_OK);
            assert_eq!(u[0], emitted);
            assert_eq!(d.u_f, u);
            assert_eq!(d.u_f_raw[0], -100.0);
            let mut n = CrfCounters::default();
            assert_eq!(unsafe { crf_controller_counters(c, &mut n) }, CRF_OK);
            assert_eq!(n.output_limited, u64::from(enabled == 1));
            unsafe { crf_controller_free(c) };
        }
    }
}
