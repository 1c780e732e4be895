//! Scenario files: defaults are the paper scenario, unknown fields and bad values are named.

use crf::sim::{self, Scenario, ScenarioError};

fn error_of(text: &str) -> String {
    match Scenario::from_toml(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn default_scenario_round_trips_through_toml() {
    let s = Scenario::default();
    let back = Scenario::from_toml(&s.to_toml()).unwrap();
    assert_eq!(back, s);
    assert_eq!(
        Scenario::from_toml("").unwrap(),
        s,
        "an empty file is the paper scenario"
    );
}

#[test]
fn unknown_fields_are_rejected_with_their_name() {
    let e = error_of("[plant]\nmass_factr = 1.2\n");
    assert!(e.contains("mass_factr"), "{e}");
    let e = error_of("[controller.aftc]\nk3 = [1.0, 1.0]\n");
    assert!(e.contains("k3"), "{e}");
    assert!(matches!(
        Scenario::from_toml("tend = 3.0"),
        Err(ScenarioError::Parse(_))
    ));
}

#[test]
fn bad_values_name_the_field_and_the_value() {
    let cases = [
        ("sample_period = -0.001", "sample_period = -0.001"),
        (
            "[plant]\ninternal_step = -1e-4",
            "plant.internal_step = -0.0001",
        ),
        (
            "[controller.aftc]\nk2 = [nan, 10.0]",
            "controller.aftc.k2[0] = NaN",
        ),
        (
            "[controller.pid]\nkd = [20.0, inf]",
            "controller.pid.kd[1] = inf",
        ),
        (
            "[controller.bounds.k_b]\noffset = [0.03, -0.05]",
            "controller.bounds.k_b.offset[0] = 0.03",
        ),
        (
            "[controller.bounds.k_b]\namplitude = [0.2, -0.13]",
            "controller.bounds.k_b.amplitude[0] = 0.2",
        ),
        ("[plant.robot]\ndisks = 0", "plant.robot.disks = 0"),
        ("[plant]\nq0 = [0.0, 0.5]", "plant.q0"),
    ];
    for (text, expected) in cases {
        let e = error_of(text);
        assert!(e.contains(expected), "{text:?}: {e}");
    }
}

#[test]
fn summary_records_the_parameters_it_ran_with() {
    let text = "name = \"short\"\nt_end = 0.5\n[controller]\nalgorithm = \"pid\"\n[controller.pid]\nkp = [12.0, 11.0]\n";
    let s = Scenario::from_toml(text).unwrap();
    let summary = sim::run(&s, |_| {}).unwrap();
    assert_eq!(summary.results.samples, 501);
    assert_eq!(summary.results.algorithm, "pid");
    let toml = summary.to_toml();
    // The [scenario] table of a summary is itself a scenario file that reproduces the run.
    let table: toml::Table = toml.parse().unwrap();
    let rerun = Scenario::from_toml(&toml::to_string(&table["scenario"]).unwrap()).unwrap();
    assert_eq!(rerun, s);
    assert_eq!(sim::run(&rerun, |_| {}).unwrap(), summary);
}

#[test]
fn partial_last_step_ends_exactly_at_t_end() {
    let s = Scenario::from_toml("t_end = 0.0125").unwrap();
    let times: Vec<f64> = s.sample_times().collect();
    assert_eq!(times.len(), 14);
    assert_eq!(*times.last().unwrap(), 0.0125);
    assert!((times[12] - 0.012).abs() < 1e-15);
}

#[test]
fn a_partial_table_keeps_the_paper_values_of_its_other_fields() {
    let s = Scenario::from_toml("[controller.bounds.k_b]\namplitude = [-0.2, -0.13]\n").unwrap();
    assert_eq!(s.controller.bounds.k_b.amplitude, [-0.2, -0.13]);
    assert_eq!(s.controller.bounds.k_b.offset, [-0.03, -0.05]);
    let s = Scenario::from_toml("[controller.reference.phi]\nomega = 0.1\n").unwrap();
    assert_eq!(s.controller.reference.phi.omega, 0.1);
    assert!(
        (s.controller.reference.phi.sin_amplitude - 2.0 * std::f64::consts::PI / 3.0).abs() < 1e-15
    );
    assert_eq!(
        s.controller.reference.theta,
        Scenario::default().controller.reference.theta
    );
}
