//! The FMI 2.0 layer through its exported functions: call sequence, GUID, arguments, logging,
//! stepping, reset, FMU states, and the closed loop against the native runner.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use crate::support;

use std::ffi::{CString, c_void};
use std::ptr::{null, null_mut};

use crf::control::Algorithm;
use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::models::{controller, robot};
use crf::sim::{self, Scenario};
use support::fmi::{Fmu, closed_loop};

#[test]
fn instantiate_rejects_wrong_or_null_guid_and_null_callbacks() {
    let log: &'static support::fmi::Log = Box::leak(Box::default());
    let cb = support::fmi::callbacks(log);
    let name = CString::new("x").unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    // SAFETY: valid strings and callbacks.
    unsafe {
        assert!(
            fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                wrong.as_ptr(),
                null(),
                &*cb,
                0,
                0
            )
            .is_null()
        );
        assert!(
            log.lock()
                .unwrap()
                .last()
                .unwrap()
                .2
                .contains("matches no model")
        );
        assert!(
            fmi2Instantiate(name.as_ptr(), fmi2CoSimulation, null(), null(), &*cb, 0, 0).is_null()
        );
        assert!(
            log.lock()
                .unwrap()
                .last()
                .unwrap()
                .2
                .contains("fmuGUID is NULL")
        );
        let guid = CString::new(robot::DESCRIPTION.guid()).unwrap();
        assert!(
            fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                null(),
                null(),
                0,
                0
            )
            .is_null()
        );
        let no_logger = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: null_mut(),
        };
        assert!(
            fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                null(),
                &no_logger,
                0,
                0
            )
            .is_null()
        );
        // An fmuType of neither interface is refused, and so is Model Exchange of a model
        // without it.
        assert!(fmi2Instantiate(name.as_ptr(), 2, guid.as_ptr(), null(), &*cb, 0, 0).is_null());
        assert!(
            log.lock()
                .unwrap()
                .last()
                .unwrap()
                .2
                .contains("fmuType = 2 is neither")
        );
        for m in crf::models::MODELS {
            let g = CString::new(m.guid()).unwrap();
            let c = fmi2Instantiate(
                name.as_ptr(),
                fmi2ModelExchange,
                g.as_ptr(),
                null(),
                &*cb,
                0,
                0,
            );
            assert_eq!(
                c.is_null(),
                m.model_exchange.is_none(),
                "{}",
                m.model_identifier
            );
            if c.is_null() {
                let last = log.lock().unwrap().last().unwrap().2.clone();
                assert!(last.contains("Co-Simulation only"), "{last}");
            }
            fmi2FreeInstance(c);
        }
        // The same binary serves both models, chosen by GUID.
        for m in crf::models::MODELS {
            let g = CString::new(m.guid()).unwrap();
            let c = fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                null(),
                &*cb,
                0,
                0,
            );
            assert!(!c.is_null());
            fmi2FreeInstance(c);
        }
    }
}

#[test]
fn guids_differ_and_follow_the_table() {
    assert_ne!(robot::DESCRIPTION.guid(), controller::DESCRIPTION.guid());
    assert_eq!(robot::DESCRIPTION.guid(), robot::DESCRIPTION.guid());
    assert_eq!(robot::DESCRIPTION.guid().len(), 38);
}

#[test]
fn an_illegal_call_is_an_error_logged_by_name_and_enters_the_error_state() {
    let f = Fmu::new(&robot::DESCRIPTION);
    assert_eq!(f.step(0.0, 1e-3), fmi2Error);
    let (status, category, text) = f.messages().last().unwrap().clone();
    assert_eq!(status, fmi2Error);
    assert_eq!(category, "logStatusError");
    assert!(
        text.starts_with("fmi2DoStep: illegal call sequence"),
        "{text}"
    );
    // Now in Error (FMI 2.0 §4.2.4): initialisation is illegal, getters are allowed, reset recovers.
    assert_eq!(fmi2EnterInitializationMode(f.c), fmi2Error);
    let vr = f.vr("mass_factor");
    let mut x = 0.0;
    assert_eq!(unsafe { fmi2GetReal(f.c, &vr, 1, &mut x) }, fmi2OK);
    assert_eq!(x, 1.2);
    assert_eq!(fmi2Reset(f.c), fmi2OK);
    f.init(None);
    assert_eq!(f.step(0.0, 1e-3), fmi2OK);
    assert_eq!(fmi2CancelStep(f.c), fmi2Error, "no step is ever pending");
    assert!(
        f.last_message()
            .starts_with("fmi2CancelStep: illegal call sequence")
    );
    assert_eq!(
        fmi2ExitInitializationMode(null_mut()),
        fmi2Error,
        "NULL instance"
    );
}

#[test]
fn bad_arguments_are_errors_that_name_the_function_and_the_value_reference() {
    let f = Fmu::new(&robot::DESCRIPTION);
    let vr_bad = 9999u32;
    let mut x = 0.0;
    unsafe {
        assert_eq!(fmi2SetReal(f.c, &vr_bad, 1, &1.0), fmi2Error);
        assert!(
            f.last_message().contains("fmi2SetReal: vr 9999"),
            "{}",
            f.last_message()
        );
        let disks = f.vr("disks");
        assert_eq!(fmi2SetReal(f.c, &disks, 1, &3.0), fmi2Error);
        assert!(
            f.last_message()
                .contains(&format!("vr {disks} (disks) is of type Integer"))
        );
        assert_eq!(fmi2SetReal(f.c, null(), 2, null()), fmi2Error);
        assert!(f.last_message().contains("NULL"));
        assert_eq!(
            fmi2SetReal(f.c, null(), 0, null()),
            fmi2OK,
            "nvr = 0 needs no arrays"
        );
        let mf = f.vr("mass_factor");
        assert_eq!(fmi2SetReal(f.c, &mf, 1, &f64::NAN), fmi2Error);
        assert!(f.last_message().contains("not a finite number"));
        assert_eq!(fmi2SetReal(f.c, &mf, 1, &-1.0), fmi2Error, "below min");
        // An atomic call: one bad value and nothing is applied.
        let vrs = [mf, vr_bad];
        assert_eq!(
            fmi2SetReal(f.c, vrs.as_ptr(), 2, [1.5, 0.0].as_ptr()),
            fmi2Error
        );
        f.init(None);
        assert_eq!(fmi2GetReal(f.c, &mf, 1, &mut x), fmi2OK);
        assert_eq!(x, 1.2);
        assert_eq!(fmi2SetReal(f.c, &mf, 1, &1.0), fmi2Error);
        assert!(
            f.last_message().contains(&format!(
                "fmi2SetReal: vr {mf} (mass_factor) is a fixed parameter"
            )),
            "{}",
            f.last_message()
        );
        let theta = f.vr("theta");
        assert_eq!(fmi2SetReal(f.c, &theta, 1, &1.0), fmi2Error);
        assert!(f.last_message().contains("is an output"));
        let mut s: fmi2String = null();
        assert_eq!(fmi2GetString(f.c, &theta, 1, &mut s), fmi2Error);
        let misaligned = (&mut x as *mut f64 as *mut u8).wrapping_add(1) as *mut f64;
        assert_eq!(fmi2GetReal(f.c, &theta, 1, misaligned), fmi2Error);
        assert!(f.last_message().contains("not aligned"));
        assert_eq!(
            fmi2GetDirectionalDerivative(f.c, null(), 0, null(), 0, null(), null_mut()),
            fmi2Error
        );
        assert!(f.last_message().contains("providesDirectionalDerivative"));
        // Errors of arguments leave the instance usable.
        assert_eq!(f.step(0.0, 1e-3), fmi2OK);
    }
}

#[test]
fn a_bad_parameter_is_reported_at_exit_of_initialisation_by_name() {
    let f = Fmu::new(&controller::DESCRIPTION);
    assert_eq!(f.set("k_c_offset1", 0.0), fmi2OK);
    assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(f.c), fmi2Error);
    let msg = f.last_message();
    let vr = f.vr("k_c_offset1");
    assert!(
        msg.contains(&format!("vr {vr} (k_c_offset1)")) && msg.contains("k_c(∞) = 0"),
        "{msg}"
    );
    // Still in initialisation mode: correct it and go on.
    assert_eq!(f.set("k_c_offset1", 0.05), fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(f.c), fmi2OK);
}

#[test]
fn debug_logging_categories() {
    let f = Fmu::new(&robot::DESCRIPTION);
    let calls = CString::new("logCalls").unwrap();
    let bogus = CString::new("logEverything").unwrap();
    unsafe {
        assert_eq!(
            fmi2SetDebugLogging(f.c, 1, 0, null()),
            fmi2OK,
            "nCategories = 0: all"
        );
        assert_eq!(fmi2SetDebugLogging(f.c, 0, 0, null()), fmi2OK);
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, null()), fmi2Error);
        assert!(f.last_message().contains("categories is NULL"));
        let list = [bogus.as_ptr()];
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, list.as_ptr()), fmi2Error);
        assert!(
            f.last_message()
                .contains("unknown log category \"logEverything\"")
        );
        let list = [null()];
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, list.as_ptr()), fmi2Error);
        let list = [calls.as_ptr()];
        let before = f.messages().len();
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, list.as_ptr()), fmi2OK);
        f.init(None);
        let traced: Vec<_> = f.messages()[before..].iter().map(|m| m.1.clone()).collect();
        assert!(
            traced.iter().all(|c| c == "logCalls") && traced.len() >= 3,
            "{traced:?}"
        );
    }
    // Every category used is declared in the model description.
    let xml = crf::fmi2::xml::model_description(f.desc);
    for (_, cat, _) in f.messages() {
        assert!(xml.contains(&format!("<Category name=\"{cat}\"")));
    }
}

#[test]
fn communication_points_step_sizes_and_stop_time() {
    let f = Fmu::new(&robot::DESCRIPTION);
    assert_eq!(f.set("internal_step", 0.02), fmi2OK);
    let h = 1.0 / 60.0;
    f.init(Some(100_000.0 * h));
    // 10⁵ steps of 1/60 s: first half with t_k = k·h, second half accumulating t += h.
    let mut t = 0.0;
    for k in 0..100_000 {
        if k < 50_000 {
            t = k as f64 * h;
        }
        assert_eq!(f.step(t, h), fmi2OK, "{}", f.last_message());
        t += h;
    }
    assert_eq!(
        f.step(t + 1e-6, h),
        fmi2Error,
        "a shifted communication point is caught"
    );
    assert!(f.last_message().contains("currentCommunicationPoint"));
    assert_eq!(f.step(t, h), fmi2Error, "beyond stopTime");
    assert!(f.last_message().contains("stopTime"));
    assert_eq!(f.step(t, 0.0), fmi2Error);
    assert_eq!(f.step(t, f64::NAN), fmi2Error);

    // Variable steps and a final partial step land exactly.
    let g = Fmu::new(&robot::DESCRIPTION);
    g.init(Some(0.0105));
    let mut t = 0.0;
    for h in [1e-3, 2.5e-3, 0.5e-3, 6e-3, 0.5e-3] {
        assert_eq!(g.step(t, h), fmi2OK, "{}", g.last_message());
        t += h;
    }
    let mut last = 0.0;
    assert_eq!(
        unsafe { fmi2GetRealStatus(g.c, fmi2LastSuccessfulTime, &mut last) },
        fmi2OK
    );
    assert!((last - 0.0105).abs() < 1e-15);
    let mut done = 1;
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(g.c, fmi2Terminated, &mut done) },
        fmi2OK
    );
    assert_eq!(done, fmi2False);
    let mut st = fmi2OK;
    assert_eq!(
        unsafe { fmi2GetStatus(g.c, fmi2DoStepStatus, &mut st) },
        fmi2Discard
    );
}

fn run_to(f: &Fmu, t_end: f64) -> Vec<f64> {
    let n = (t_end / 1e-3).round() as usize;
    let vrs: Vec<u32> = (f.desc.variables.iter())
        .filter(|v| v.ty == crf::fmi::variables::VarType::Real)
        .map(|v| v.vr)
        .collect();
    let mut out = vec![0.0; vrs.len()];
    for k in 0..n {
        f.set("u_F1", (k as f64 * 1e-3).sin());
        f.set("u_F2", 0.5);
        assert_eq!(f.step(k as f64 * 1e-3, 1e-3), fmi2OK);
    }
    f.get_many(&vrs, &mut out);
    out
}

#[test]
fn reset_gives_a_bit_identical_second_run() {
    let f = Fmu::new(&robot::DESCRIPTION);
    f.init(None);
    let first = run_to(&f, 11.0);
    assert_eq!(fmi2Reset(f.c), fmi2OK);
    f.init(None);
    let second = run_to(&f, 11.0);
    assert_eq!(
        first.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        second.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
}

#[test]
fn fmu_state_round_trip_in_memory_and_serialised_and_garbage_is_rejected() {
    let f = Fmu::new(&controller::DESCRIPTION);
    f.init(None);
    let ctrl_in = ["theta", "phi", "theta_dot", "phi_dot"];
    let drive = |f: &Fmu, k0: usize, n: usize| -> Vec<f64> {
        let mut u = vec![];
        for k in k0..k0 + n {
            let t = k as f64 * 1e-3;
            for (i, name) in ctrl_in.iter().enumerate() {
                f.set(name, 0.01 * (t + i as f64).sin());
            }
            u.push(f.get("u_F1"));
            u.push(f.get("delta_hat2"));
            assert_eq!(f.step(t, 1e-3), fmi2OK);
        }
        u
    };
    drive(&f, 0, 500);
    let mut state: fmi2FMUstate = null_mut();
    unsafe {
        assert_eq!(fmi2GetFMUstate(f.c, &mut state), fmi2OK);
        let after = drive(&f, 500, 300);
        assert_eq!(fmi2SetFMUstate(f.c, state), fmi2OK);
        assert_eq!(drive(&f, 500, 300), after, "restored in memory");

        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(f.c, state, &mut size), fmi2OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(
            fmi2SerializeFMUstate(f.c, state, bytes.as_mut_ptr(), size),
            fmi2OK
        );
        assert_eq!(
            fmi2SerializeFMUstate(f.c, state, bytes.as_mut_ptr(), size - 1),
            fmi2Error
        );

        // Another instance (as another process would) continues identically.
        let g = Fmu::new(&controller::DESCRIPTION);
        let mut restored: fmi2FMUstate = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(g.c, bytes.as_ptr(), size, &mut restored),
            fmi2OK
        );
        assert_eq!(fmi2SetFMUstate(g.c, restored), fmi2OK);
        assert_eq!(drive(&g, 500, 300), after, "restored from bytes");

        // Garbage: flipped byte, truncated, foreign model, random bytes.
        let mut flipped = bytes.clone();
        flipped[size / 2] ^= 0x40;
        let mut junk: fmi2FMUstate = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(g.c, flipped.as_ptr(), size, &mut junk),
            fmi2Error
        );
        assert!(
            g.last_message().contains("checksum"),
            "{}",
            g.last_message()
        );
        assert_eq!(
            fmi2DeSerializeFMUstate(g.c, bytes.as_ptr(), size - 8, &mut junk),
            fmi2Error
        );
        let noise: Vec<fmi2Byte> = (0..size).map(|i| (i * 7919 % 251) as fmi2Byte).collect();
        assert_eq!(
            fmi2DeSerializeFMUstate(g.c, noise.as_ptr(), size, &mut junk),
            fmi2Error
        );
        let p = Fmu::new(&robot::DESCRIPTION);
        assert_eq!(
            fmi2DeSerializeFMUstate(p.c, bytes.as_ptr(), size, &mut junk),
            fmi2Error
        );
        assert!(junk.is_null());
        // A foreign pointer as FMU state is rejected, not dereferenced as ours.
        let mut fake = [0u64; 8];
        assert_eq!(
            fmi2SetFMUstate(g.c, fake.as_mut_ptr() as *mut c_void),
            fmi2Error
        );

        assert_eq!(fmi2FreeFMUstate(f.c, &mut state), fmi2OK);
        assert!(state.is_null());
        assert_eq!(fmi2FreeFMUstate(g.c, &mut restored), fmi2OK);
    }
}

#[test]
fn controller_output_responds_to_inputs_at_the_same_point() {
    let f = Fmu::new(&controller::DESCRIPTION);
    f.init(None);
    f.set("theta", 0.0);
    let u0 = f.get("u_F1");
    f.set("theta", 0.01);
    let u1 = f.get("u_F1");
    assert_ne!(u0, u1, "direct feedthrough: no one-step delay");
    // And the model structure says so.
    let xml = crf::fmi2::xml::model_description(&controller::DESCRIPTION);
    let idx = controller::U_F1 + 1;
    assert!(xml.contains(&format!(r#"<Unknown index="{idx}" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>"#)));
    // The joint state the controller reads depends on no input, so the loop has no algebraic
    // part; the diagnostics u and xi follow u_F in Model Exchange, and say so.
    let plant_xml = crf::fmi2::xml::model_description(&robot::DESCRIPTION);
    for vr in [robot::THETA, robot::PHI, robot::THETA_DOT, robot::PHI_DOT] {
        let idx = vr + 1;
        assert!(plant_xml.contains(&format!(r#"<Unknown index="{idx}" dependencies=""/>"#)));
    }
    let u1 = robot::U1 + 1;
    assert!(plant_xml.contains(&format!(r#"<Unknown index="{u1}" dependencies="1" "#)));
}

#[test]
fn fmu_closed_loop_equals_the_native_runner() {
    for algorithm in Algorithm::ALL {
        let e1 = closed_loop(algorithm as i32, 12.0);
        let mut s = Scenario::default();
        s.controller.algorithm = algorithm;
        s.t_end = 12.0;
        let mut native = vec![];
        sim::run(&s, |r| native.push([r.control.e1[0], r.control.e1[1]])).unwrap();
        assert_eq!(e1.len(), native.len());
        let worst = e1
            .iter()
            .zip(&native)
            .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
            .fold(0.0, f64::max);
        assert_eq!(
            worst, 0.0,
            "{algorithm:?}: bit-identical to the native runner"
        );
    }
}

#[test]
fn events_are_logged_once_in_their_category() {
    let events = CString::new("logEvents").unwrap();
    let list = [events.as_ptr()];
    let plant = Fmu::new(&robot::DESCRIPTION);
    assert_eq!(plant.set("internal_step", 0.01), fmi2OK);
    assert_eq!(
        unsafe { fmi2SetDebugLogging(plant.c, 1, 1, list.as_ptr()) },
        fmi2OK
    );
    plant.init(None);
    let mut t = 0.0;
    for _ in 0..1100 {
        assert_eq!(plant.step(t, 0.01), fmi2OK);
        t += 0.01;
    }
    let logged: Vec<_> = plant
        .messages()
        .into_iter()
        .filter(|m| m.1 == "logEvents")
        .collect();
    assert_eq!(logged.len(), 1, "{logged:?}");
    assert!(
        logged[0]
            .2
            .starts_with("actuator faults active from t = 10 s"),
        "{}",
        logged[0].2
    );

    let ctrl = Fmu::new(&controller::DESCRIPTION);
    assert_eq!(
        unsafe { fmi2SetDebugLogging(ctrl.c, 1, 1, list.as_ptr()) },
        fmi2OK
    );
    ctrl.init(None);
    let mut t = 0.0;
    for _ in 0..3000 {
        assert_eq!(ctrl.step(t, 1e-3), fmi2OK); // inputs stay 0: e1 = −q_d leaves the bounds
        t += 1e-3;
    }
    // The command also passes the output limit here (tests/fmi/fmi2_safe_output.rs); the bound
    // exit is logged once.
    let logged: Vec<_> = ctrl
        .messages()
        .into_iter()
        .filter(|m| m.1 == "logEvents" && !m.2.starts_with("output limit on"))
        .collect();
    assert_eq!(logged.len(), 1, "{logged:?}");
    assert!(
        logged[0]
            .2
            .contains("left the prescribed bounds for the first time")
    );
    // Without the category enabled, nothing of it reaches the logger.
    let quiet = Fmu::new(&robot::DESCRIPTION);
    quiet.init(None);
    for k in 0..20 {
        quiet.step(k as f64 * 1e-3, 1e-3);
    }
    assert!(quiet.messages().is_empty());
}

/// The `integrator` parameter reaches the plant: through the FMU, each scheme gives the core
/// plant's bits under the same held forces, and the two schemes differ.
#[test]
fn the_integrator_parameter_selects_the_scheme() {
    use crf::robot::integrator::Integrator;
    use crf::robot::{Plant, PlantParams};
    use nalgebra::Vector2;
    let run_fmu = |scheme: Option<i32>| {
        let f = Fmu::new(&robot::DESCRIPTION);
        if let Some(x) = scheme {
            assert_eq!(f.set_int("integrator", x), fmi2OK);
        }
        f.init(None);
        let mut t = 0.0;
        for k in 0..2000 {
            assert_eq!(f.set("u_F1", 2.0 + f64::from(k) * 1e-3), fmi2OK);
            assert_eq!(f.step(t, 1e-3), fmi2OK);
            t += 1e-3;
        }
        [f.get("theta"), f.get("phi")]
    };
    let run_core = |integrator: Integrator| {
        let mut p = Plant::new(PlantParams {
            integrator,
            ..PlantParams::default()
        })
        .unwrap();
        let mut t = 0.0;
        for k in 0..2000 {
            p.step(t, 1e-3, Vector2::new(2.0 + f64::from(k) * 1e-3, 0.0));
            t += 1e-3;
        }
        [p.q()[0], p.q()[1]]
    };
    let (rk6, rk4) = (run_fmu(None), run_fmu(Some(2)));
    assert_eq!(rk6, run_core(Integrator::Rk6));
    assert_eq!(rk6, run_fmu(Some(1)));
    assert_eq!(rk4, run_core(Integrator::Rk4));
    assert_ne!(rk6, rk4, "the parameter did not reach the plant");
    // Outside the Enumeration's items: refused by name.
    let f = Fmu::new(&robot::DESCRIPTION);
    assert_ne!(f.set_int("integrator", 3), fmi2OK);
    assert!(
        f.last_message().contains("integrator"),
        "{}",
        f.last_message()
    );
}
