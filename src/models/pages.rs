//! The Markdown of the pages that describe the two FMUs: docs/reference/variables.md (both
//! models' variable references) and what each FMU's `documentation/index.html` is made of
//! besides its plots and links (the overview of the model with its defaults, and its variable
//! reference). Every default these pages state is taken
//! from the core's `Default` values or the variable table, so the pages cannot disagree with
//! the FMU; the variable reference is `crate::fmi::reference`, the same text in both.

use std::fmt::Write;

use super::{MODELS, controller, robot};
use crate::control::{ControllerParams, fourier};
use crate::fmi::model::ModelDescription;
use crate::fmi::reference;
use crate::fmi::variables::Variable;
use crate::robot::PlantParams;

/// `` `name` = value unit ``: a default as the pages state it, with the value formatted as the
/// variable reference formats the variable's start (`tools/crf-fmu/tests/fmu_documentation.rs` reads these
/// back and compares them with the table).
fn stated(desc: &ModelDescription, name: &str, value: f64) -> String {
    let v: &Variable = desc
        .by_name(name)
        .unwrap_or_else(|| panic!("{} has no variable {name}", desc.model_identifier));
    let text = reference::value_text(v, value);
    match v.unit {
        Some(u) => format!("`{name}` = {text} {u}"),
        None => format!("`{name}` = {text}"),
    }
}

/// What the plant is and how it integrates, with its defaults from `PlantParams::default()`.
fn robot_overview() -> String {
    let d = &robot::DESCRIPTION;
    let p = PlantParams::default();
    let integrator = p.integrator.item().name;
    let scheme = p.integrator.item().description;
    let mut s = String::new();
    let _ = write!(
        s,
        "The **plant** of the closed loop: a 2-DOF multi-backbone continuum robot with a \
         constant-curvature, lumped-mass Lagrange model (aluminium disks on four NiTi backbones, \
         a tool mass at the tip, gravity along −z). The state is the bending angle θ and the \
         bending-plane angle φ with their rates. The true plant differs from the controller's \
         nominal model: masses and inertias scaled by `mass_factor`, the friction F_b, the \
         disturbance d and actuator faults u = ρ u_F + ς from `fault_onset` on, each switchable \
         by a parameter. Forces are force-equivalent generalised forces in N (torque per lever \
         arm `r_norm`).\n\n\
         Defaults: {}, {}, {}, {}, {}, {}, {}.\n\n",
        stated(d, "length", p.robot.length),
        stated(d, "pitch_radius", p.robot.pitch_radius),
        stated(d, "disks", p.robot.disks as f64),
        stated(d, "tip_mass", p.robot.tip_mass),
        stated(d, "mass_factor", p.mass_factor),
        stated(d, "fault_onset", p.faults.onset),
        stated(d, "r_norm", p.robot.r_norm),
    );
    let _ = writeln!(
        s,
        "Integration by default: {integrator} ({}), with internal steps of at most {} ms \
         ({}, {}). The internal steps land exactly on every communication point and on the \
         fault onset; the input is held over each communication step. Outputs at a \
         communication point are evaluated with the force of the step that ended there, so none \
         of them depends on the input of the next step (`dependencies=\"\"`): connect `theta`, \
         `phi`, `theta_dot`, `phi_dot` to the controller's inputs and its `u_F1`, `u_F2` back, \
         without an algebraic loop.",
        scheme.split(" (").next().unwrap_or(scheme),
        p.internal_step * 1e3,
        stated(d, "integrator", p.integrator as i32 as f64),
        stated(d, "internal_step", p.internal_step),
    );
    s
}

/// What the controller is, with its default algorithm from `ControllerParams::default()`.
fn controller_overview() -> String {
    let d = &controller::DESCRIPTION;
    let c = ControllerParams::default();
    let algorithms: Vec<String> = controller::ALGORITHM
        .items
        .iter()
        .map(|i| format!("{} ({})", i.name, i.value))
        .collect();
    format!(
        "The **controller**: the paper's adaptive fault-tolerant control (AFTC) with prescribed \
         performance: an asymmetric time-varying barrier Lyapunov function keeps the tracking \
         error e1 inside (k_b(t), k_c(t)), a {}-term Fourier series approximates the lumped \
         unknown term, and a nonlinear disturbance observer estimates the rest (sign-corrected \
         reading R2 of the printed observer). Parameter `algorithm` selects {}; every gain, bound \
         coefficient and the nominal model are parameters, with the paper's Table 1 values as \
         defaults.\n\n\
         Defaults: {}, {}.\n\n\
         Direct feedthrough: `u_F1`, `u_F2` depend on the inputs at the same communication \
         point, so a master that sets the measured state and then reads the force gets the \
         control for that state, with no one-step delay. A step then advances the adaptive \
         states (forward Euler over the step). `bound_ok` is false at a sample where e1 touches \
         or leaves the bounds.\n",
        fourier::N_BASIS,
        algorithms.join(", "),
        stated(d, "algorithm", c.algorithm as i32 as f64),
        stated(
            d,
            "output_limit_enabled",
            if c.output_limit.enabled { 1.0 } else { 0.0 }
        ),
    )
}

/// What the model is and its defaults, in Markdown (no heading).
pub fn overview(desc: &ModelDescription) -> String {
    match desc.model_identifier {
        "ContinuumRobot" => robot_overview(),
        "AftcController" => controller_overview(),
        other => panic!("no overview for {other}"),
    }
}

/// The pages of the variable reference, as (file name in docs/reference/, Markdown):
/// variables.md, which says what the tables hold and links one page per FMU, and that page,
/// `<model identifier>.md`, with every variable of the FMU in both standards.
pub fn variable_pages() -> Vec<(String, String)> {
    const GENERATED: &str = "<!-- Generated from the variable tables (src/models/robot.rs, \
         src/models/controller.rs) by `make generate`; tests/fmi/model_description.rs fails \
         when this file differs. -->";
    let mut index = format!(
        "# Variable reference\n\n{GENERATED}\n\n\
         Every variable of the two FMUs, for FMI 2.0 and FMI 3.0: value reference (`vr`), \
         causality, variability, type, unit, start value, range and description. Outputs have \
         no start value (`initial=\"calculated\"`); parameters are `initial=\"exact\"` and can \
         be set until initialisation ends. Each FMU carries the same tables in its \
         `documentation/index.html`.\n\n"
    );
    let mut pages = Vec::new();
    for m in MODELS {
        let file = format!("{}.md", m.model_identifier);
        let _ = writeln!(
            index,
            "- [{}]({file}): {}",
            m.model_identifier,
            reference::cell(m.description)
        );
        let page = format!(
            "# {}: variable reference\n\n{GENERATED}\n\n{}\n\n{}\n\
             What the columns hold: [variables.md](variables.md).\n\n{}",
            m.model_identifier,
            reference::cell(m.description),
            overview(m),
            reference::model_reference(m, 2)
        );
        pages.push((file, page));
    }
    pages.insert(0, ("variables.md".to_string(), index));
    pages
}
