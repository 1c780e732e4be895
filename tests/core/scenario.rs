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

/// docs/reference/scenario.md against the page generated from the key declaration; with
/// CRF_REGENERATE=1 (`make generate`) the file is written first.
#[test]
fn checked_in_scenario_reference_matches_the_key_declaration() {
    crate::support::regenerate::check_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/reference/scenario.md"),
        &crf::sim::pages::scenario_page(),
    );
}

fn declared() -> std::collections::BTreeSet<String> {
    crf::sim::scenario::KEYS
        .iter()
        .map(|k| k.path.clone())
        .collect()
}

/// The declaration and the parser's structs agree: the keys of the default scenario, as
/// `crf scenario` prints it, are exactly the declared keys, each with the declared type.
#[test]
fn the_declared_keys_are_exactly_the_keys_of_a_scenario() {
    let text = Scenario::default().to_toml();
    let mut leaves = Vec::new();
    crf::sim::scenario::leaves("", &toml::Value::Table(text.parse().unwrap()), &mut leaves);
    let leaves: std::collections::BTreeSet<String> = leaves.into_iter().collect();
    let declared = declared();
    assert_eq!(
        declared.len(),
        crf::sim::scenario::KEYS.len(),
        "a key declared twice"
    );
    let undeclared: Vec<_> = leaves.difference(&declared).collect();
    let missing: Vec<_> = declared.difference(&leaves).collect();
    assert!(
        undeclared.is_empty(),
        "keys of a scenario not declared: {undeclared:?}"
    );
    assert!(
        missing.is_empty(),
        "declared keys no scenario has: {missing:?}"
    );
    for k in crf::sim::scenario::KEYS.iter() {
        let v = crf::sim::scenario::default_of(&k.path).unwrap();
        assert_eq!(v.type_str(), k.ty.name(), "type of {}", k.path);
        if !k.ty.choices().is_empty() {
            assert!(k.ty.choices().contains(&v.as_str().unwrap().to_string()));
        }
    }
}

/// The default scenario with `value` at `path`, as a file.
fn with(path: &str, value: toml::Value) -> String {
    let mut root = toml::Value::try_from(Scenario::default()).unwrap();
    *crf::models::bind::slot(&mut root, path).unwrap() = value;
    toml::to_string(&root).unwrap()
}

/// Every declared key is read into the scenario: set to another value (every allowed value of
/// a choice), the parsed scenario holds it at that key, or the validation refuses it by name.
#[test]
fn every_declared_key_is_accepted_and_read() {
    use crf::sim::scenario::{KEYS, KeyType, default_of};
    for k in KEYS.iter() {
        let default = default_of(&k.path).unwrap();
        let values: Vec<toml::Value> = match k.ty {
            KeyType::Float => {
                let x = default.as_float().unwrap();
                vec![toml::Value::Float(if x == 0.0 { 1e-3 } else { x * 1.01 })]
            }
            KeyType::Integer => {
                let i = default.as_integer().unwrap();
                let max = k.max.map_or(i64::MAX, |m| m as i64);
                vec![toml::Value::Integer(if i < max { i + 1 } else { i - 1 })]
            }
            KeyType::Boolean => vec![toml::Value::Boolean(!default.as_bool().unwrap())],
            KeyType::String => vec![toml::Value::String("another".into())],
            KeyType::Choice(_) => {
                k.ty.choices()
                    .into_iter()
                    .map(toml::Value::String)
                    .collect()
            }
        };
        for value in values {
            let text = with(&k.path, value.clone());
            match Scenario::from_toml(&text) {
                Ok(s) => {
                    let got = default_of_scenario(&s, &k.path);
                    assert_eq!(got, value, "{} = {value} read back as {got}", k.path);
                }
                Err(ScenarioError::Invalid(e)) => {
                    let array = k.path.split('[').next().unwrap();
                    assert!(e.field.starts_with(array), "{} = {value}: {e}", k.path);
                }
                Err(e) => panic!("{} = {value} refused: {e}", k.path),
            }
        }
    }
}

fn default_of_scenario(s: &Scenario, path: &str) -> toml::Value {
    let mut root = toml::Value::try_from(s).unwrap();
    crf::models::bind::slot(&mut root, path).unwrap().clone()
}

/// A key the declaration does not list is refused by name, in every table of the file, and so
/// is an array element beyond the declared ones.
#[test]
fn an_undeclared_key_is_refused_in_every_table() {
    let mut tables = std::collections::BTreeSet::new();
    for k in crf::sim::scenario::KEYS.iter() {
        let parent = k.path.rsplit_once('.').map_or("", |(p, _)| p);
        tables.insert(parent.to_string());
    }
    assert!(tables.contains("") && tables.contains("plant.robot"));
    for table in tables {
        let path = crf::params::path(&table, "not_a_key");
        let mut root = toml::Value::try_from(Scenario::default()).unwrap();
        let parent = if table.is_empty() {
            &mut root
        } else {
            crf::models::bind::slot(&mut root, &table).unwrap()
        };
        parent
            .as_table_mut()
            .unwrap()
            .insert("not_a_key".into(), toml::Value::Float(1.0));
        let e = error_of(&toml::to_string(&root).unwrap());
        assert!(e.contains(&format!("`{path}`")), "{path}: {e}");
    }
    let e = error_of("[plant]\nq0 = [0.0, 0.0, 0.0]\n");
    assert!(e.contains("plant.q0[2]"), "{e}");
}
