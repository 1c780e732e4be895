//! `ClosedLoop.ssp`: an SSP 1.0 archive with both FMUs under `resources/` and a
//! `SystemStructure.ssd` that wires them. Everything in the SSD comes from the variable tables:
//! one connector per input and output, one connection per input that the other model outputs
//! under the same name, every parameter's start value (the paper scenario) as a parameter
//! binding, and the models' common default experiment.

use std::fmt::Write as _;
use std::fs::File;
use std::io::Write as _;
use std::path::Path;

use crf::fmi::model::ModelDescription;
use crf::fmi::variables::{Causality, VarType, Variable};
use crf::fmi2::xml::{escape, unit_element};
use zip::write::SimpleFileOptions;

/// One FMU in the system: the component name and the model it instantiates.
pub struct Component<'a> {
    pub name: &'a str,
    pub model: &'a ModelDescription,
}

impl Component<'_> {
    fn source(&self) -> String {
        format!("resources/{}.fmu", self.model.model_identifier)
    }
}

/// A connection from an output of one component to the input of the same name of another.
#[derive(Debug, PartialEq)]
pub struct Connection<'a> {
    pub from: &'a str,
    pub to: &'a str,
    pub variable: &'static str,
}

fn connectors(m: &ModelDescription) -> impl Iterator<Item = &'static Variable> {
    m.variables
        .iter()
        .filter(|v| matches!(v.causality, Causality::Input | Causality::Output))
}

/// Every input fed by an output of the same name in another component.
pub fn connections<'a>(components: &[Component<'a>]) -> Vec<Connection<'a>> {
    let mut out = vec![];
    for sink in components {
        for input in sink.model.variables.iter() {
            if input.causality != Causality::Input {
                continue;
            }
            for source in components.iter().filter(|c| c.name != sink.name) {
                let feeds = source.model.by_name(input.name).is_some_and(|o| {
                    o.causality == Causality::Output && o.ty == input.ty && o.unit == input.unit
                });
                if feeds {
                    out.push(Connection {
                        from: source.name,
                        to: sink.name,
                        variable: input.name,
                    });
                }
            }
        }
    }
    out
}

/// The SSC type element of a connector.
fn type_element(v: &Variable) -> String {
    match (v.ty, v.unit) {
        (VarType::Real, Some(u)) => format!(r#"<ssc:Real unit="{}"/>"#, escape(u)),
        (VarType::Real, None) => "<ssc:Real/>".into(),
        (VarType::Integer, _) => "<ssc:Integer/>".into(),
        (VarType::Boolean, _) => "<ssc:Boolean/>".into(),
        // No connector is an enumeration; were one added, this names it plainly.
        (VarType::Enumeration(e), _) => format!(r#"<ssc:Enumeration name="{}"/>"#, escape(e.name)),
    }
}

/// The SSV value element of a parameter. Enumerations are written as their integer value:
/// libcosim aborts on `ssv:Enumeration`, and fmpy sets enumerations through fmi2SetInteger.
fn parameter_value(v: &Variable, x: f64) -> String {
    match v.ty {
        VarType::Real => format!(r#"<ssv:Real value="{x:?}"/>"#),
        VarType::Integer | VarType::Enumeration(_) => {
            format!(r#"<ssv:Integer value="{}"/>"#, x as i64)
        }
        VarType::Boolean => format!(r#"<ssv:Boolean value="{}"/>"#, x != 0.0),
    }
}

/// The name of the parameter set every component binds (`ecos --parameterSet`, libcosim).
pub const PARAMETER_SET: &str = "paper";

pub fn system_structure(name: &str, components: &[Component<'_>]) -> Result<String, String> {
    let (start, stop, step) = components
        .first()
        .ok_or("a system needs components")?
        .model
        .default_experiment;
    if let Some(c) = components
        .iter()
        .find(|c| c.model.default_experiment != (start, stop, step))
    {
        return Err(format!(
            "{} has a different default experiment",
            c.model.model_identifier
        ));
    }
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" version="1.0" name="{}" generationTool="crf {}">"#,
        escape(name),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        w,
        r#"  <ssd:System name="{}" description="The paper scenario of Xu 2024: the controller's forces drive the plant, the plant's joint state feeds the controller">"#,
        escape(name)
    );
    let _ = writeln!(w, "    <ssd:Elements>");
    for c in components {
        component(w, c);
    }
    let _ = writeln!(w, "    </ssd:Elements>");
    let _ = writeln!(w, "    <ssd:Connections>");
    for c in connections(components) {
        let _ = writeln!(
            w,
            r#"      <ssd:Connection startElement="{}" startConnector="{v}" endElement="{}" endConnector="{v}"/>"#,
            escape(c.from),
            escape(c.to),
            v = escape(c.variable)
        );
    }
    let _ = writeln!(w, "    </ssd:Connections>");
    let _ = writeln!(w, "  </ssd:System>");
    unit_definitions(w, components);
    // libcosim takes its step size from the OSP annotation and crashes without one.
    let _ = writeln!(
        w,
        r#"  <ssd:DefaultExperiment startTime="{start:?}" stopTime="{stop:?}">"#
    );
    let _ = writeln!(w, "    <ssd:Annotations>");
    let _ = writeln!(
        w,
        r#"      <ssc:Annotation type="com.opensimulationplatform"><osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="{step:?}"/></osp:Algorithm></ssc:Annotation>"#
    );
    let _ = writeln!(w, "    </ssd:Annotations>");
    let _ = writeln!(w, "  </ssd:DefaultExperiment>");
    let _ = writeln!(w, "</ssd:SystemStructureDescription>");
    Ok(x)
}

fn component(w: &mut String, c: &Component<'_>) {
    let _ = writeln!(
        w,
        r#"      <ssd:Component name="{}" type="application/x-fmu-sharedlibrary" source="{}">"#,
        escape(c.name),
        escape(&c.source())
    );
    let _ = writeln!(w, "        <ssd:Connectors>");
    for v in connectors(c.model) {
        let _ = writeln!(
            w,
            r#"          <ssd:Connector name="{}" kind="{}">{}</ssd:Connector>"#,
            escape(v.name),
            v.causality.xml_name(),
            type_element(v)
        );
    }
    let _ = writeln!(w, "        </ssd:Connectors>");
    let _ = writeln!(w, "        <ssd:ParameterBindings>");
    let _ = writeln!(w, "          <ssd:ParameterBinding>");
    let _ = writeln!(w, "            <ssd:ParameterValues>");
    let _ = writeln!(
        w,
        r#"              <ssv:ParameterSet version="1.0" name="{PARAMETER_SET}">"#
    );
    let _ = writeln!(w, "                <ssv:Parameters>");
    for v in c.model.variables {
        if let (Causality::Parameter, Some(x)) = (v.causality, v.start) {
            let _ = writeln!(
                w,
                r#"                  <ssv:Parameter name="{}">{}</ssv:Parameter>"#,
                escape(v.name),
                parameter_value(v, x)
            );
        }
    }
    let _ = writeln!(w, "                </ssv:Parameters>");
    let _ = writeln!(w, "              </ssv:ParameterSet>");
    let _ = writeln!(w, "            </ssd:ParameterValues>");
    let _ = writeln!(w, "          </ssd:ParameterBinding>");
    let _ = writeln!(w, "        </ssd:ParameterBindings>");
    let _ = writeln!(w, "      </ssd:Component>");
}

/// The units the connectors name, with the same base-unit exponents as the model descriptions.
fn unit_definitions(w: &mut String, components: &[Component<'_>]) {
    let mut used: Vec<&str> = components
        .iter()
        .flat_map(|c| connectors(c.model))
        .filter_map(|v| v.unit)
        .collect();
    used.sort_unstable();
    used.dedup();
    if used.is_empty() {
        return;
    }
    let _ = writeln!(w, "  <ssd:Units>");
    for name in used {
        let _ = writeln!(w, "    {}", unit_element(name, "ssc:"));
    }
    let _ = writeln!(w, "  </ssd:Units>");
}

/// Writes the archive: the SSD and each component's FMU from `fmus` (built just before).
pub fn write_ssp(
    path: &Path,
    name: &str,
    components: &[Component<'_>],
    fmus: &Path,
) -> Result<(), String> {
    let ssd = system_structure(name, components)?;
    let fail = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let mut z = zip::ZipWriter::new(File::create(path).map_err(|e| fail(&e))?);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    z.start_file("SystemStructure.ssd", opts)
        .map_err(|e| fail(&e))?;
    z.write_all(ssd.as_bytes()).map_err(|e| fail(&e))?;
    for c in components {
        let fmu = fmus.join(format!("{}.fmu", c.model.model_identifier));
        let bytes = std::fs::read(&fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
        // Stored, not deflated again: an FMU is already a compressed archive.
        let stored =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
        z.start_file(c.source(), stored).map_err(|e| fail(&e))?;
        z.write_all(&bytes).map_err(|e| fail(&e))?;
    }
    z.finish().map_err(|e| fail(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crf::models::{controller, robot};

    fn closed_loop() -> [Component<'static>; 2] {
        [
            Component {
                name: "robot",
                model: &robot::DESCRIPTION,
            },
            Component {
                name: "controller",
                model: &controller::DESCRIPTION,
            },
        ]
    }

    #[test]
    fn the_closed_loop_has_the_four_measurements_and_the_two_forces() {
        let c = closed_loop();
        let got: Vec<(&str, &str, &str)> = connections(&c)
            .iter()
            .map(|c| (c.from, c.to, c.variable))
            .collect();
        assert_eq!(
            got,
            [
                ("controller", "robot", "u_F1"),
                ("controller", "robot", "u_F2"),
                ("robot", "controller", "theta"),
                ("robot", "controller", "phi"),
                ("robot", "controller", "theta_dot"),
                ("robot", "controller", "phi_dot"),
            ]
        );
    }

    #[test]
    fn every_parameter_is_bound_once_with_its_start_value() {
        let ssd = system_structure("ClosedLoop", &closed_loop()).unwrap();
        for m in [&robot::DESCRIPTION, &controller::DESCRIPTION] {
            for v in m.variables {
                let tag = format!(r#"<ssv:Parameter name="{}">"#, v.name);
                let n = ssd.matches(&tag).count();
                match v.causality {
                    Causality::Parameter => assert_eq!(n, 1, "{}", v.name),
                    _ => assert_eq!(n, 0, "{}", v.name),
                }
            }
        }
        assert!(ssd.contains(r#"<ssv:Parameter name="mass_factor"><ssv:Real value="1.2"/>"#));
        assert!(ssd.contains(r#"<ssv:Parameter name="algorithm"><ssv:Integer value="1"/>"#));
        assert!(ssd.contains(r#"<osp:FixedStepAlgorithm baseStepSize="0.001"/>"#));
    }
}
