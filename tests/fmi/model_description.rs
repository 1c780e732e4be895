//! The variable tables against the core and the checked-in model descriptions and terminals.
//! `CRF_REGENERATE=1 cargo test -p crf --test fmi model_description::` rewrites
//! modelDescription/*.xml, modelDescription/fmi3/*.xml,
//! modelDescription/fmi3/*.terminalsAndIcons.xml and the variable reference
//! docs/reference/variables.md.

use std::collections::BTreeSet;
use std::path::Path;

use crf::control::ControllerParams;
use crf::fmi::model::ModelDescription;
use crf::fmi::terminals::{self, Direction, MatchingRule, Member, Terminal, signal};
use crf::fmi::units;
use crf::fmi::variables::{Causality, VarType};
use crf::fmi2::xml::model_description;
use crf::models::{MODELS, bind, controller, robot};
use crf::robot::PlantParams;

use crate::support::regenerate::check_file;

#[test]
fn checked_in_model_descriptions_match_the_tables() {
    check_drift("modelDescription", ".xml", model_description);
}

/// Each model's generated file against the checked-in `<folder>/<model><suffix>`; with
/// CRF_REGENERATE=1 (`make generate`) the file is written first.
fn check_drift(folder: &str, suffix: &str, generate: fn(&ModelDescription) -> String) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(folder);
    for m in MODELS {
        check_file(
            &dir.join(format!("{}{suffix}", m.model_identifier)),
            &generate(m),
        );
    }
}

/// docs/reference/variables.md and the page of each FMU against the Markdown generated from the
/// variable tables.
#[test]
fn checked_in_variable_reference_matches_the_tables() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/reference");
    for (file, generated) in crf::models::pages::variable_pages() {
        check_file(&dir.join(&file), &generated);
    }
}

/// Every variable of both tables has its row in the reference, with its value reference,
/// start, unit and type in both standards, and FMI 3.0's `time` its own row.
#[test]
fn variable_reference_has_a_row_per_variable() {
    use crf::fmi::reference::{start_text, type_text};
    let pages = crf::models::pages::variable_pages();
    for m in MODELS {
        let file = format!("{}.md", m.model_identifier);
        let section = &pages
            .iter()
            .find(|(f, _)| *f == file)
            .unwrap_or_else(|| panic!("no page for {}", m.model_identifier))
            .1;
        let rows: Vec<Vec<&str>> = section
            .lines()
            .filter(|l| l.starts_with("| `"))
            .map(|l| l.trim_matches('|').split(" | ").map(str::trim).collect())
            .collect();
        for v in m.variables {
            let row = rows
                .iter()
                .find(|r| r[0] == format!("`{}`", v.name))
                .unwrap_or_else(|| panic!("{}: no row for {}", m.model_identifier, v.name));
            assert_eq!(row[1], v.vr.to_string(), "{}", v.name);
            assert_eq!(row[4], type_text(v.ty), "{}", v.name);
            assert_eq!(row[5], v.unit.unwrap_or(""), "{}", v.name);
            assert_eq!(row[6], start_text(v), "{}", v.name);
        }
        let time = rows.iter().find(|r| r[0] == "`time`").expect("time row");
        assert_eq!(time[1], m.time_vr().to_string());
        assert_eq!(time[2], "independent");
        for e in m.enumerations {
            for i in e.items {
                assert!(
                    rows.iter()
                        .any(|r| r[0] == format!("`{}`", i.name) && r[1] == i.value.to_string()),
                    "{}: no item {}",
                    e.name,
                    i.name
                );
            }
        }
    }
}

#[test]
fn generation_tool_names_the_crate_version() {
    // The version `crf --version` prints (CHANGELOG.md), so an FMU says which release made it.
    let tool = format!(
        "generationTool=\"crf {} (generated from the variable table)\"",
        env!("CARGO_PKG_VERSION")
    );
    for m in MODELS {
        let xml = model_description(m);
        assert!(xml.contains(&tool), "{}: no {tool}", m.model_identifier);
        // The guid is ModelDescription::guid, a hash of the interface without the version, so
        // a release that changes no variable keeps it.
        assert!(xml.contains(&format!("guid=\"{}\"", m.guid())));
    }
}

#[test]
fn value_references_are_positions_and_names_are_unique() {
    for m in MODELS {
        let mut names = BTreeSet::new();
        for (i, v) in m.variables.iter().enumerate() {
            // Positions, but for the one FMI 3.0's time holds.
            let skip = usize::from(v.vr > m.time_vr());
            assert_eq!(v.vr as usize, i + skip, "{}", v.name);
            assert_ne!(
                v.vr,
                m.time_vr(),
                "{} takes the value reference of time",
                v.name
            );
            assert_eq!(m.variable(v.vr), Some(v), "{}", v.name);
            assert!(names.insert(v.name), "duplicate name {}", v.name);
            assert!(!v.description.is_empty(), "{} has no description", v.name);
            if let Some(u) = v.unit {
                assert!(
                    units::lookup(u).is_some(),
                    "unit {u} of {} undefined",
                    v.name
                );
            }
            // The knowns: inputs, and Model Exchange's continuous states.
            for d in v.depends_on {
                let known = m.variable(*d).unwrap();
                assert!(
                    known.causality == Causality::Input || m.state(*d).is_some(),
                    "{} depends on {}, neither an input nor a continuous state",
                    v.name,
                    known.name
                );
            }
            // A path exactly for the core's parameters; the FMU's own settings have none.
            assert_eq!(
                v.causality == Causality::Parameter && !v.is_setting(),
                !v.path.is_empty(),
                "{}",
                v.name
            );
        }
    }
    assert!(controller::VARIABLES.iter().any(|v| v.is_setting()));
}

/// Every leaf of a serialised parameter struct, as `a.b[0].c` paths.
fn leaves(prefix: &str, v: &toml::Value, out: &mut BTreeSet<String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(&p, x, out);
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                leaves(&format!("{prefix}[{i}]"), x, out);
            }
        }
        _ => {
            out.insert(prefix.to_string());
        }
    }
}

fn covers_every_core_parameter_with_its_default_as_start(
    m: &ModelDescription,
    defaults: toml::Value,
) {
    let mut all = BTreeSet::new();
    leaves("", &defaults, &mut all);
    let mut root = defaults.clone();
    let mut bound = BTreeSet::new();
    for v in m
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter && !v.is_setting())
    {
        assert!(bound.insert(v.path.to_string()), "{} bound twice", v.path);
        let value = bind::slot(&mut root, v.path).unwrap_or_else(|| panic!("no {}", v.path));
        let expected = bind::number_of(v, value).unwrap_or_else(|| panic!("type of {}", v.name));
        assert_eq!(
            v.start,
            Some(expected),
            "start of {} vs the core default",
            v.name
        );
        if let VarType::Enumeration(e) = v.ty {
            assert!(e.item(expected as i32).is_some());
        }
    }
    let missing: Vec<_> = all.difference(&bound).collect();
    assert!(
        missing.is_empty(),
        "{}: core parameters without a variable: {missing:?}",
        m.model_name
    );
}

#[test]
fn every_core_parameter_is_an_fmu_parameter_starting_at_its_default() {
    covers_every_core_parameter_with_its_default_as_start(
        &robot::DESCRIPTION,
        toml::Value::try_from(PlantParams::default()).unwrap(),
    );
    covers_every_core_parameter_with_its_default_as_start(
        &controller::DESCRIPTION,
        toml::Value::try_from(ControllerParams::default()).unwrap(),
    );
}

#[test]
fn parameters_reach_the_core() {
    let mut values = robot::DESCRIPTION.start_values();
    let v = robot::DESCRIPTION.by_name("rho_mean2").unwrap();
    values[v.vr as usize] = 0.25;
    let p: PlantParams = bind::params(robot::VARIABLES, &values).unwrap();
    assert_eq!(p.faults.rho_mean[1], 0.25);
    assert_eq!(
        p,
        PlantParams {
            faults: crf::robot::faults::FaultParams {
                rho_mean: [0.7, 0.25],
                ..p.faults
            },
            ..PlantParams::default()
        }
    );
    let mut values = controller::DESCRIPTION.start_values();
    let alg = controller::DESCRIPTION.by_name("algorithm").unwrap();
    values[alg.vr as usize] = 3.0;
    let c: ControllerParams = bind::params(controller::VARIABLES, &values).unwrap();
    assert_eq!(c.algorithm, crf::control::Algorithm::Afftc);
}

/// modelDescription/fmi3/*.xml, checked in beside the FMI 2.0 ones and regenerated by the same
/// `make generate` (this test, with CRF_REGENERATE set).
#[test]
fn checked_in_fmi3_model_descriptions_match_the_tables() {
    check_drift(
        "modelDescription/fmi3",
        ".xml",
        crf::fmi3::xml::model_description,
    );
}

/// The terminals and icons file each FMU carries under terminalsAndIcons/, checked in beside the
/// FMI 3.0 model descriptions and regenerated by the same `make generate`.
#[test]
fn checked_in_terminals_and_icons_match_the_terminal_tables() {
    check_drift(
        "modelDescription/fmi3",
        ".terminalsAndIcons.xml",
        crf::fmi3::terminals::terminals_and_icons,
    );
}

#[test]
fn every_terminal_member_is_a_variable_of_its_table() {
    for m in MODELS {
        assert!(!m.terminals.is_empty(), "{} has no terminals", m.model_name);
        terminals::check(m).unwrap_or_else(|e| panic!("{}: {e}", m.model_name));
        let xml = crf::fmi3::terminals::terminals_and_icons(m);
        for t in m.terminals {
            for member in t.members {
                let v = m.by_name(member.variable).unwrap();
                assert!(matches!(v.causality, Causality::Input | Causality::Output));
                assert!(
                    xml.contains(&format!(
                        r#"<TerminalMemberVariable variableName="{}" memberName="{}" variableKind="signal"/>"#,
                        xml_escape(v.name),
                        xml_escape(member.member)
                    )),
                    "{}: {} missing from terminalsAndIcons.xml",
                    m.model_name,
                    v.name
                );
            }
        }
    }
}

/// The check the writer relies on refuses a member that is not in the table, a terminal of
/// mixed causality, a member name used twice and a terminal name used twice.
#[test]
fn terminal_check_refuses_what_the_table_does_not_back() {
    const fn bad(name: &'static str, members: &'static [Member]) -> Terminal {
        Terminal {
            name,
            kind: "_crf_Test",
            matching_rule: MatchingRule::Plug,
            description: "",
            members,
            color: [0, 0, 0],
        }
    }
    static MISSING: [Terminal; 1] = [bad("q", &[signal("theta"), signal("thetaa")])];
    static MIXED: [Terminal; 1] = [bad("q", &[signal("theta"), signal("u_F1")])];
    static TWICE: [Terminal; 1] = [bad(
        "q",
        &[
            signal("theta"),
            Member {
                variable: "phi",
                member: "theta",
            },
        ],
    )];
    static SAME_NAME: [Terminal; 2] = [bad("q", &[signal("theta")]), bad("q", &[signal("phi")])];
    for (terminals, expected) in [
        (
            &MISSING[..],
            "member thetaa names the variable thetaa, which the table lacks",
        ),
        (&MIXED[..], "terminal q mixes causalities"),
        (&TWICE[..], "member name theta used twice"),
        (&SAME_NAME[..], "terminal q declared twice"),
    ] {
        let m = ModelDescription {
            terminals,
            ..robot::DESCRIPTION
        };
        let e = terminals::check(&m).expect_err(expected);
        assert!(e.contains(expected), "{e}");
        assert!(crf::fmi3::terminals::layout(&m).is_err());
    }
}

/// Connecting the two models terminal to terminal (same name and kind, `plug`, members matched
/// by memberName, each member an output on one side and an input on the other) gives exactly
/// the closed loop that ClosedLoop.ssp wires by variable name.
#[test]
fn connecting_by_terminals_closes_the_loop_of_the_ssp() {
    let (a, b) = (&robot::DESCRIPTION, &controller::DESCRIPTION);
    let mut by_terminal = BTreeSet::new();
    for ta in a.terminals {
        let Some(tb) = b.terminals.iter().find(|t| t.name == ta.name) else {
            continue;
        };
        assert_eq!(ta, tb, "terminal {} differs between the models", ta.name);
        assert_eq!(ta.matching_rule, MatchingRule::Plug);
        for member in ta.members {
            let mb = tb
                .members
                .iter()
                .find(|m| m.member == member.member)
                .unwrap();
            let (va, vb) = (
                a.by_name(member.variable).unwrap(),
                b.by_name(mb.variable).unwrap(),
            );
            let wire = match (va.causality, vb.causality) {
                (Causality::Output, Causality::Input) => (a.model_name, va.name, b.model_name),
                (Causality::Input, Causality::Output) => (b.model_name, vb.name, a.model_name),
                other => panic!("{}.{}: {other:?}", ta.name, member.member),
            };
            assert_eq!((va.unit, va.ty), (vb.unit, vb.ty), "{}", va.name);
            by_terminal.insert(wire);
        }
    }
    let mut by_name = BTreeSet::new();
    for (from, to) in [(a, b), (b, a)] {
        for input in to
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
        {
            if from
                .by_name(input.name)
                .is_some_and(|o| o.causality == Causality::Output)
            {
                by_name.insert((from.model_name, input.name, to.model_name));
            }
        }
    }
    assert_eq!(by_terminal.len(), 6);
    assert_eq!(by_terminal, by_name);
}

/// Inputs on the left edge, outputs on the right, none overlapping, and the XML's fmiVersion is
/// the FMI 3.0 model description's (FMI 3.0 §2.4.9: they must match).
#[test]
fn terminal_layout_puts_inputs_left_and_outputs_right() {
    for m in MODELS {
        let placed = crf::fmi3::terminals::layout(m).unwrap();
        assert_eq!(placed.len(), m.terminals.len());
        for (i, p) in placed.iter().enumerate() {
            assert_eq!(p.terminal.name, m.terminals[i].name, "painting order");
            let [x1, y1, x2, y2] = p.extent;
            assert!(x1 < x2 && y1 < y2);
            let e = crf::fmi3::terminals::EXTENT;
            match p.direction {
                Direction::In => assert!(x2 <= -e + crf::fmi3::terminals::OVERLAP),
                Direction::Out => assert!(x1 >= e - crf::fmi3::terminals::OVERLAP),
            }
            assert!(y1 >= -e && y2 <= e, "{}", p.terminal.name);
            for q in &placed[..i] {
                let [u1, v1, u2, v2] = q.extent;
                assert!(x2 <= u1 || u2 <= x1 || y2 <= v1 || v2 <= y1, "overlap");
            }
        }
        let xml = crf::fmi3::terminals::terminals_and_icons(m);
        assert!(xml.contains(r#"<fmiTerminalsAndIcons fmiVersion="3.0">"#));
        assert!(crf::fmi3::xml::model_description(m).contains(r#"fmiVersion="3.0""#));
    }
}

/// The attributes of the variable with value reference `vr` in a model description: the text
/// from its `name=` to the end of its type element (FMI 2.0 puts unit, start, ... on the inner
/// type element, FMI 3.0 on the variable element itself).
fn declared(xml: &str, vr: u32, name: &str) -> String {
    let key = format!("name=\"{}\" valueReference=\"{vr}\"", xml_escape(name));
    let start = xml
        .find(&key)
        .unwrap_or_else(|| panic!("{key} not declared"));
    let end = start + xml[start..].find("/>").unwrap();
    let text = &xml[start..end];
    // Drop the FMI 2.0 wrapper between the variable's attributes and its type's attributes.
    let mut attrs: Vec<String> = Vec::new();
    for part in text.split(['>', '<']) {
        let part = part.trim();
        for ty in [
            "Real",
            "Integer",
            "Boolean",
            "Enumeration",
            "Float64",
            "Int32",
        ] {
            if let Some(rest) = part
                .strip_prefix(ty)
                .filter(|r| r.is_empty() || r.starts_with(' '))
            {
                attrs.push(rest.trim().to_string());
                break;
            }
        }
        if part.starts_with("name=") {
            attrs.push(part.to_string());
        }
    }
    attrs.retain(|a| !a.is_empty());
    attrs.join(" ")
}

/// The declaration without its `derivative` attribute, and that attribute's number.
fn without_derivative(attrs: String) -> (String, Option<u32>) {
    let Some(start) = attrs.find(" derivative=\"") else {
        return (attrs, None);
    };
    let value_start = start + " derivative=\"".len();
    let len = attrs[value_start..].find('"').unwrap();
    let number = attrs[value_start..value_start + len].parse().unwrap();
    let rest = format!("{}{}", &attrs[..start], &attrs[value_start + len + 1..]);
    (rest, Some(number))
}

fn xml_escape(s: &str) -> String {
    crf::fmi2::xml::escape(s)
}

#[test]
fn fmi3_declares_the_same_variables_as_fmi2() {
    for m in MODELS {
        let two = model_description(m);
        let three = crf::fmi3::xml::model_description(m);
        assert!(three.contains(&format!("instantiationToken=\"{}\"", m.guid())));
        for v in m.variables {
            let (a, state2) = without_derivative(declared(&two, v.vr, v.name));
            let (b, state3) = without_derivative(declared(&three, v.vr, v.name));
            assert_eq!(a, b, "{}: FMI 2.0 and FMI 3.0 declarations differ", v.name);
            // `derivative` names the same state: FMI 2.0 by 1-based index, FMI 3.0 by vr.
            let by_index = state2.map(|i| m.variables[i as usize - 1].vr);
            assert_eq!(
                by_index, state3,
                "{}: derivative of different states",
                v.name
            );
            assert_eq!(state3, m.state_of_derivative(v.vr).map(|s| s.state));
            let ty = match v.ty {
                VarType::Real => "Float64",
                VarType::Integer => "Int32",
                VarType::Boolean => "Boolean",
                VarType::Enumeration(_) => "Enumeration",
            };
            assert!(
                three.contains(&format!(
                    "<{ty} name=\"{}\" valueReference=\"{}\"",
                    xml_escape(v.name),
                    v.vr
                )),
                "{}: not a {ty} in FMI 3.0",
                v.name
            );
            if v.causality == Causality::Output {
                let deps: Vec<String> = v.depends_on.iter().map(u32::to_string).collect();
                assert!(
                    three.contains(&format!(
                        "<Output valueReference=\"{}\" dependencies=\"{}\"",
                        v.vr,
                        deps.join(" ")
                    )),
                    "{}: FMI 3.0 dependencies differ from the table",
                    v.name
                );
            }
        }
    }
}

/// A variable appended after the released ones goes around FMI 3.0's `time`: its value
/// reference skips `time_vr`, getters find it there, and FMI 2.0's ModelStructure still names
/// it by its position in ModelVariables, which past the gap is not its value reference plus one.
#[test]
fn appended_variables_skip_the_value_reference_of_time() {
    use crf::fmi::Standard;
    use crf::fmi::variables::{input, numbered, output, position};
    let rows = numbered(
        2,
        [input("a", "", ""), input("b", "", ""), input("c", "", "")],
    );
    assert_eq!(rows.map(|v| v.vr), [0, 1, 3]);
    assert_eq!(position(&["a", "b", "c"], 2, "c"), 3);

    // The table as released, which ended at time, with one output appended.
    let time = robot::DESCRIPTION.time_vr();
    let released = robot::VARIABLES.iter().take_while(|v| v.vr < time);
    let mut vars: Vec<_> = released.copied().collect();
    assert_eq!(vars.len(), time as usize);
    let mut appended = output("appended", "N", &[robot::U_F2], "An appended output");
    appended.vr = time + 1;
    vars.push(appended);
    let m = ModelDescription {
        variables: Box::leak(vars.into_boxed_slice()),
        model_exchange: None,
        ..robot::DESCRIPTION
    };
    assert_eq!(m.variable(time + 1).map(|v| v.name), Some("appended"));
    assert_eq!(m.variable(time), None);
    assert_eq!(m.variable(time - 1), robot::DESCRIPTION.variable(time - 1));
    assert_eq!(m.start_values().len(), time as usize + 2);
    assert_eq!(m.vr_range(Standard::Fmi3), format!("0 to {}", time + 1));
    assert_eq!(
        m.vr_range(Standard::Fmi2),
        format!("0 to {} except {time}", time + 1)
    );
    let xml2 = model_description(&m);
    let index = time + 1; // its 1-based position among the ModelVariables
    let unknown =
        format!(r#"<Unknown index="{index}" dependencies="2" dependenciesKind="dependent"/>"#);
    assert!(xml2.contains(&unknown), "FMI 2.0: {unknown} missing");
    let xml3 = crf::fmi3::xml::model_description(&m);
    assert!(xml3.contains(&format!(r#"name="appended" valueReference="{}""#, time + 1)));
    assert!(xml3.contains(&format!(r#"name="time" valueReference="{time}""#)));
    // The plant's own appended rows (Model Exchange's state derivatives) did the same.
    assert_eq!(robot::DER_THETA, time + 1);
    assert_eq!(
        robot::DESCRIPTION.variable(time + 1).map(|v| v.name),
        Some("der(theta)")
    );
}
