//! include/crf_fmi2.h: cbindgen's declarations of the 44 FMI 2.0 exports. It fails on drift and
//! when an export is missing; tests/python/test_c_abi.py compiles it against the official
//! fmi2Functions.h. `CRF_REGENERATE=1 cargo test -p crf --test capi fmi2_header::` rewrites it.

use std::path::Path;

/// The FMI 2.0 API: 25 common functions, 10 of Model Exchange and 9 of Co-Simulation.
const FMI2: [&str; 44] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

fn generated() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen-fmi2.toml")).unwrap();
    let mut out = Vec::new();
    cbindgen::Builder::new()
        .with_config(config)
        .with_src(root.join("src/fmi2/exports.rs"))
        .generate()
        .expect("cbindgen generates crf_fmi2.h")
        .write(&mut out);
    String::from_utf8(out).unwrap()
}

#[test]
fn checked_in_fmi2_header_matches_the_exports() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("include/crf_fmi2.h");
    crate::support::regenerate::check_file(&path, &generated());
}

#[test]
fn declares_exactly_the_44_functions_of_both_interfaces() {
    let h = generated();
    let declared: Vec<&str> = h
        .lines()
        .filter(|l| !l.starts_with(' ') && !l.starts_with('#') && l.contains('('))
        .filter_map(|l| l.split('(').next()?.rsplit([' ', '*']).next())
        .filter(|n| n.starts_with("fmi2"))
        .collect();
    let mut sorted = declared.clone();
    sorted.sort_unstable();
    let mut expected = FMI2.to_vec();
    expected.sort_unstable();
    assert_eq!(sorted, expected);
    assert!(h.contains("#include \"fmi2Functions.h\""));
}
