//! The FMI 3.0 exports called directly: FMU-state blobs are refused across standards (the
//! standard is part of the blob's kind, docs/fmi3.md §2), DoStep's flags, and the variable
//! dependencies equal the model description's declarations.

use std::ffi::{CString, c_char};
use std::ptr::{null, null_mut};

use crf::fmi2::exports as f2;
use crf::fmi2::types::*;
use crf::fmi3::exports::*;
use crf::fmi3::types::*;
use crf::models::controller;

unsafe extern "C" fn log3(_: *mut std::ffi::c_void, _: fmi3Status, _: fmi3String, _: fmi3String) {}

use crate::support::fmi as support;

static LOG: support::Log = std::sync::Mutex::new(Vec::new());

fn token() -> CString {
    CString::new(controller::DESCRIPTION.guid()).unwrap()
}

fn fmi3_instance() -> fmi3Instance {
    let t = token();
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"c3".as_ptr(),
            t.as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            null_mut(),
            Some(log3),
            None,
        )
    };
    assert!(!c.is_null());
    c
}

fn fmi2_instance() -> fmi2Component {
    let t = token();
    let cb = support::callbacks(&LOG);
    let c = unsafe {
        f2::fmi2Instantiate(
            c"c2".as_ptr(),
            fmi2CoSimulation,
            t.as_ptr(),
            null(),
            &*cb,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    c
}

fn serialize3(c: fmi3Instance) -> Vec<u8> {
    let mut s: fmi3FMUState = null_mut();
    assert_eq!(unsafe { fmi3GetFMUState(c, &mut s) }, fmi3OK);
    let mut n = 0;
    assert_eq!(unsafe { fmi3SerializedFMUStateSize(c, s, &mut n) }, fmi3OK);
    let mut blob = vec![0u8; n];
    assert_eq!(
        unsafe { fmi3SerializeFMUState(c, s, blob.as_mut_ptr(), n) },
        fmi3OK
    );
    assert_eq!(unsafe { fmi3FreeFMUState(c, &mut s) }, fmi3OK);
    blob
}

fn serialize2(c: fmi2Component) -> Vec<u8> {
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { f2::fmi2GetFMUstate(c, &mut s) }, fmi2OK);
    let mut n = 0;
    assert_eq!(
        unsafe { f2::fmi2SerializedFMUstateSize(c, s, &mut n) },
        fmi2OK
    );
    let mut blob = vec![0u8; n];
    let p = blob.as_mut_ptr() as *mut c_char;
    assert_eq!(unsafe { f2::fmi2SerializeFMUstate(c, s, p, n) }, fmi2OK);
    assert_eq!(unsafe { f2::fmi2FreeFMUstate(c, &mut s) }, fmi2OK);
    blob
}

#[test]
fn state_blobs_are_refused_across_standards_and_accepted_within() {
    let c3 = fmi3_instance();
    let c2 = fmi2_instance();
    let b3 = serialize3(c3);
    let b2 = serialize2(c2);
    let mut s: fmi3FMUState = null_mut();
    // Within a standard: accepted.
    assert_eq!(
        unsafe { fmi3DeserializeFMUState(c3, b3.as_ptr(), b3.len(), &mut s) },
        fmi3OK
    );
    assert_eq!(unsafe { fmi3SetFMUState(c3, s) }, fmi3OK);
    assert_eq!(unsafe { fmi3FreeFMUState(c3, &mut s) }, fmi3OK);
    // Across: refused both ways, the same model and interface notwithstanding.
    assert_eq!(
        unsafe { fmi3DeserializeFMUState(c3, b2.as_ptr(), b2.len(), &mut s) },
        fmi3Error
    );
    let mut s2: fmi2FMUstate = null_mut();
    let p = b3.as_ptr() as *const c_char;
    assert_eq!(
        unsafe { f2::fmi2DeSerializeFMUstate(c2, p, b3.len(), &mut s2) },
        fmi2Error
    );
    unsafe {
        fmi3FreeInstance(c3);
        f2::fmi2FreeInstance(c2);
    }
}

#[test]
fn do_step_reports_truthfully() {
    let c = fmi3_instance();
    assert_eq!(
        fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, 1.0),
        fmi3OK
    );
    assert_eq!(fmi3ExitInitializationMode(c), fmi3OK);
    let (mut ev, mut term, mut early, mut last) = (true, true, true, -1.0);
    let st = unsafe {
        fmi3DoStep(
            c, 0.0, 1e-3, true, &mut ev, &mut term, &mut early, &mut last,
        )
    };
    assert_eq!(st, fmi3OK);
    assert!(!ev && !term && !early);
    assert_eq!(last, 1e-3);
    // A step that does not start at the FMU's time fails and leaves lastSuccessfulTime there.
    let st = unsafe {
        fmi3DoStep(
            c, 0.5, 1e-3, true, &mut ev, &mut term, &mut early, &mut last,
        )
    };
    assert_eq!(st, fmi3Error);
    assert_eq!(last, 1e-3);
    unsafe { fmi3FreeInstance(c) };

    unsafe { fmi3FreeInstance(c) };
}

/// `name="value"` of an XML element written on one line.
fn attr<'a>(line: &'a str, name: &str) -> Option<&'a str> {
    let at = line.find(&format!(" {name}=\""))? + name.len() + 3;
    Some(&line[at..at + line[at..].find('"')?])
}

/// The dependencies the checked-in model description declares, read from the XML itself (not
/// from the table): `<Output>` after initialisation; before it the `<InitialUnknown>`, where a
/// missing `dependencies` attribute means every known of Initialization Mode (FMI 3.0 §2.4.8:
/// inputs, initial = exact, the independent variable).
fn declared(xml: &str, vr: u32, initial: bool) -> Option<Vec<u32>> {
    let element = if initial {
        "<InitialUnknown "
    } else {
        "<Output "
    };
    let vr_text = vr.to_string();
    let line = xml
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with(element) && attr(l, "valueReference") == Some(&vr_text))?;
    let list = |d: &str| d.split_whitespace().map(|x| x.parse().unwrap()).collect();
    Some(match attr(line, "dependencies") {
        Some(d) => list(d),
        None => xml
            .lines()
            .filter(|l| {
                attr(l, "causality").is_some_and(|c| c == "input" || c == "independent")
                    || attr(l, "initial") == Some("exact")
            })
            .map(|l| attr(l, "valueReference").unwrap().parse().unwrap())
            .collect(),
    })
}

/// fmi3Get(NumberOf)VariableDependencies, in Initialization Mode and in Step Mode, equal what
/// `modelDescription/fmi3/AftcController.xml` declares; non-outputs are refused.
#[test]
fn dependencies_are_the_model_descriptions() {
    let xml = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/fmi3/AftcController.xml"
    ))
    .unwrap();
    let c = fmi3_instance();
    assert_eq!(
        fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
        fmi3OK
    );
    let mut checked = 0;
    for initial in [true, false] {
        if !initial {
            assert_eq!(fmi3ExitInitializationMode(c), fmi3OK);
        }
        for v in controller::DESCRIPTION.variables {
            let mut n = usize::MAX;
            let st = unsafe { fmi3GetNumberOfVariableDependencies(c, v.vr, &mut n) };
            let Some(want) = declared(&xml, v.vr, initial) else {
                assert_eq!(st, fmi3Error, "{}: not an unknown", v.name);
                // The refusal entered Terminated (FMI 3.0 §2.3): start over where we were.
                assert_eq!(fmi3Reset(c), fmi3OK);
                assert_eq!(
                    fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                    fmi3OK
                );
                if !initial {
                    assert_eq!(fmi3ExitInitializationMode(c), fmi3OK);
                }
                continue;
            };
            assert_eq!((st, n), (fmi3OK, want.len()), "{}", v.name);
            let (mut ed, mut ind, mut ei) = (vec![9; n], vec![0; n], vec![9; n]);
            let mut kinds = vec![0; n];
            let st = unsafe {
                fmi3GetVariableDependencies(
                    c,
                    v.vr,
                    ed.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    ei.as_mut_ptr(),
                    kinds.as_mut_ptr(),
                    n,
                )
            };
            assert_eq!(st, fmi3OK);
            assert_eq!(ind, want, "{} (initial: {initial})", v.name);
            assert!(kinds.iter().all(|k| *k == fmi3Dependent));
            assert!(ed.iter().chain(&ei).all(|i| *i == 0));
            checked += 1;
        }
    }
    assert!(checked > 20, "{checked}");
    unsafe { fmi3FreeInstance(c) };
}

use crate::support::fmi3 as host3;

/// The value reference the checked-in model description gives `time` (read from the XML, not
/// from the table, which does not hold it).
fn declared_time_vr(model: &str) -> u32 {
    let path = format!(
        "{}/modelDescription/fmi3/{model}.xml",
        env!("CARGO_MANIFEST_DIR")
    );
    let xml = std::fs::read_to_string(path).unwrap();
    let line = xml
        .lines()
        .find(|l| attr(l, "causality") == Some("independent"))
        .expect("an independent variable");
    assert_eq!(attr(line, "name"), Some("time"));
    attr(line, "valueReference").unwrap().parse().unwrap()
}

/// fmi3GetFloat64 on the independent variable returns the instance's time in every state that
/// allows a get (FMI 3.0 §2.4.7: the independent variable is read, never set); a set, and a
/// value reference past it, are refused with a message that names it and the valid range.
#[test]
fn the_independent_variable_reads_as_the_current_time() {
    for desc in crf::models::MODELS {
        let vr = declared_time_vr(desc.model_identifier);
        let h = host3::Host3::new(desc, "time");
        let time = |h: &host3::Host3| {
            let mut t = [f64::NAN];
            assert_eq!(h.get_float64(&[vr], &mut t), fmi3OK, "{:?}", h.records());
            t[0]
        };
        assert_eq!(time(&h), 0.0, "Instantiated");
        assert_eq!(
            fmi3EnterInitializationMode(h.c, false, 0.0, 2.5, true, 9.0),
            fmi3OK
        );
        assert_eq!(time(&h), 2.5, "Initialization Mode");
        // Beside other variables, in one call: each gets its own value.
        let theta = h.vr("theta");
        let mut both = [f64::NAN; 2];
        assert_eq!(h.get_float64(&[theta, vr], &mut both), fmi3OK);
        assert_eq!(both[1], 2.5);
        assert_eq!(fmi3ExitInitializationMode(h.c), fmi3OK);
        assert_eq!(time(&h), 2.5, "Step Mode");
        let mut t = 2.5;
        for k in 0..3 {
            assert_eq!(h.step(t, 1e-3).0, fmi3OK);
            t += 1e-3;
            assert_eq!(time(&h), t, "after step {k}");
        }
        assert_eq!(fmi3Terminate(h.c), fmi3OK);
        assert_eq!(time(&h), t, "Terminated");

        // A set is refused by name; the error enters Terminated (FMI 3.0 §2.3).
        assert_eq!(fmi3Reset(h.c), fmi3OK);
        let x = 1.0;
        // SAFETY: one element each.
        assert_eq!(unsafe { fmi3SetFloat64(h.c, &vr, 1, &x, 1) }, fmi3Error);
        let last = h.records().pop().unwrap().text;
        assert!(
            last.contains(&format!("vr {vr} (time) is the independent variable")),
            "{last}"
        );
        // Through another getter family: the type is named, not "not a variable".
        assert_eq!(fmi3Reset(h.c), fmi3OK);
        let mut i = 0i64;
        // SAFETY: one element each.
        assert_eq!(unsafe { fmi3GetInt64(h.c, &vr, 1, &mut i, 1) }, fmi3Error);
        let last = h.records().pop().unwrap().text;
        assert!(
            last.contains("(time) is of type Float64, not Int64"),
            "{last}"
        );
        // One past the last value reference, time's or a variable's: the range is stated
        // inclusively.
        assert_eq!(fmi3Reset(h.c), fmi3OK);
        let end = desc.variables.iter().map(|v| v.vr).max().unwrap().max(vr);
        let mut t = [0.0];
        assert_eq!(h.get_float64(&[end + 1], &mut t), fmi3Error);
        let last = h.records().pop().unwrap().text;
        assert!(
            last.contains(&format!(
                "vr {} is not a variable of {} (its value references are 0 to {end})",
                end + 1,
                desc.model_name
            )),
            "{last}"
        );
    }
}
