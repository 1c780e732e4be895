//! The variable table: each model declares its variables once, and `fmi2Get*/fmi2Set*`, the
//! start values, `modelDescription.xml` and the GUID are all derived from it.

use super::Standard;
use crate::enumeration::Enumeration;

/// Variable type. Values of every type are stored as `f64` (exact for fmi2Integer and booleans).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    Enumeration(&'static Enumeration),
}

impl VarType {
    pub fn xml_name(&self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::Enumeration(_) => "Enumeration",
        }
    }

    /// The FMI 2.0 getter/setter family that serves this type.
    pub fn access(&self) -> Access {
        self.access_in(Standard::Fmi2)
    }

    /// The getter/setter family that serves this type: FMI 2.0 reads enumerations through
    /// fmi2GetInteger, FMI 3.0 through fmi3GetInt64 (FMI 3.0 §2.2.6.2).
    pub fn access_in(&self, standard: Standard) -> Access {
        match (self, standard) {
            (VarType::Real, _) => Access::Real,
            (VarType::Integer, _) | (VarType::Enumeration(_), Standard::Fmi2) => Access::Integer,
            (VarType::Enumeration(_), Standard::Fmi3) => Access::Int64,
            (VarType::Boolean, _) => Access::Boolean,
        }
    }

    /// The type's name in the standard's model description (FMI 3.0 names the width).
    pub fn type_name(&self, standard: Standard) -> &'static str {
        match (self, standard) {
            (_, Standard::Fmi2) => self.xml_name(),
            (VarType::Real, Standard::Fmi3) => "Float64",
            (VarType::Integer, Standard::Fmi3) => "Int32",
            (VarType::Boolean, Standard::Fmi3) => "Boolean",
            (VarType::Enumeration(_), Standard::Fmi3) => "Enumeration",
        }
    }
}

/// Which `fmi2Get*/fmi2Set*` family a call came through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    Real,
    Integer,
    Boolean,
    String,
    /// FMI 3.0's fmi3GetInt64/fmi3SetInt64, which serve enumerations.
    Int64,
    /// An FMI 3.0 family no variable of ours has (Float32, UInt8, Binary, ...).
    None,
}

impl Access {
    pub fn name(self) -> &'static str {
        match self {
            Access::Real => "Real",
            Access::Integer => "Integer",
            Access::Boolean => "Boolean",
            Access::String => "String",
            Access::Int64 => "Int64",
            Access::None => "this type",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
    /// Computed but not an output: the state derivatives `der(x)` of Model Exchange.
    Local,
}

impl Causality {
    pub fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn xml_name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// One scalar variable. The value reference is the variable's index in its table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// Start value (booleans 0/1, enumerations their item value); outputs have none (calculated).
    pub start: Option<f64>,
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
    /// Outputs and state derivatives: value references of the knowns this one depends on
    /// (`ModelStructure` dependencies): the inputs, and in Model Exchange the continuous
    /// states. A Co-Simulation output's dependence on an input is its value at the same
    /// communication point.
    pub depends_on: &'static [u32],
    /// Parameters: where the value goes in the core's parameter struct, as a path such as
    /// `faults.rho_mean[0]` (the same spelling as scenario files and `ParamError`).
    pub path: &'static str,
}

impl Variable {
    /// `initial` attribute per FMI 2.0 Table 2 for the combinations we use.
    pub fn initial(&self) -> Option<&'static str> {
        match self.causality {
            Causality::Parameter => Some("exact"),
            Causality::Input => None,
            Causality::Output | Causality::Local => Some("calculated"),
        }
    }

    /// A parameter of the FMU itself rather than of the core (declared by `setting`).
    pub fn is_setting(&self) -> bool {
        self.causality == Causality::Parameter && self.path.is_empty()
    }

    /// Whether the model computes it (an output or a local), so that reading it needs the
    /// model's current values.
    pub fn is_computed(&self) -> bool {
        matches!(self.causality, Causality::Output | Causality::Local)
    }

    /// Whether fmi2Set* may change it in the given phase.
    pub fn settable(&self, phase: SetPhase) -> bool {
        match (self.causality, phase) {
            (Causality::Output | Causality::Local, _) => false,
            (Causality::Input, _) => true,
            (Causality::Parameter, SetPhase::BeforeInit) => true,
            (Causality::Parameter, SetPhase::Running) => false,
        }
    }
}

/// Instantiated and initialisation mode, or after initialisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetPhase {
    BeforeInit,
    Running,
}

// Constructors that keep the tables short and uniform. Value references are assigned by
// [`numbered`]: a variable's vr is its position in the table, past the one FMI 3.0's `time`
// holds. A model writes its table with [`variables!`], which calls them with the start values
// read from the core's defaults.

/// Declares a model's variable table once, as rows of the constructors below with the name and
/// the parameter path written as Rust tokens, not strings:
///
/// ```ignore
/// variables! {
///     pub static VARIABLES, const NAMES from ControllerParams, const TIME_VR = 111;
///     input(theta, "rad", "Measured bending angle theta"),
///     output(e1_1, "rad", Q1, "Tracking error e1 = theta - theta_d (8)"),
///     derivative(theta, "rad/s", &[THETA_DOT], "Derivative of theta"), // named der(theta)
///     setting(sample_period, 1e-3, "s", "Model Exchange: the sample period"),
///     param(K1_1, aftc.k1[0], "1/s", "AFTC: K1 of the virtual control (21), theta").min(0.0),
///     flag(pid_saturate, pid.saturate, "PID: clamp |u_F| at pid_limit"),
///     integer(nominal_disks, nominal.disks, 1, 32, "Nominal model: moving disks"),
///     choice(algorithm, algorithm, &ALGORITHM, "Control law (the items of Algorithm)"),
/// }
/// ```
///
/// A parameter's start value is the field its path names in `ControllerParams::DEFAULT`, read at
/// compile time, so the table cannot disagree with the core's `Default` and a misspelt path
/// does not compile. The constructor's argument types check the field's: `param` takes an
/// `f64`, `flag` a `bool`, `integer` a `u32`; `choice` takes the enumeration's discriminant.
/// A `setting` is a parameter of the FMU itself, not of the core (it has no path, so the core's
/// parameter structs and scenario files never see it): the model reads it from the value store.
/// `NAMES` lists the names in table order, for [`position`] to derive value references from
/// (the table's own output dependencies may name them without a cycle); a name declared twice
/// does not compile. `TIME_VR` is the value reference of FMI 3.0's `time`, which the rows skip:
/// it is the one the model released `time` with, so that rows appended later leave it alone.
macro_rules! variables {
    (
        $vis:vis static $table:ident, const $names:ident from $defaults:ident,
        const $time:ident = $time_vr:literal;
        $( $kind:ident ( $name:ident $(, $($arg:tt)*)? ) $( . $method:ident ( $($marg:tt)* ) )* ),* $(,)?
    ) => {
        const $names: &[&str] = &[$($crate::fmi::variables::variables!(@name $kind $name)),*];
        const _: () = $crate::fmi::variables::assert_unique($names);
        /// The value reference of FMI 3.0's independent variable `time`.
        pub const $time: u32 = $time_vr;
        $vis static $table: &[$crate::fmi::variables::Variable] =
            &$crate::fmi::variables::numbered($time, [$(
                $crate::fmi::variables::variables!(@row $defaults; $kind $name; $($($arg)*)?)
                    $( . $method ( $($marg)* ) )*
            ),*]);
    };
    (@row $d:ident; input $name:ident; $unit:literal, $desc:literal) => {
        $crate::fmi::variables::input(stringify!($name), $unit, $desc)
    };
    (@row $d:ident; output $name:ident; $unit:literal, $deps:expr, $desc:literal) => {
        $crate::fmi::variables::output(stringify!($name), $unit, $deps, $desc)
    };
    (@row $d:ident; setting $name:ident; $start:literal, $unit:literal, $desc:literal) => {
        $crate::fmi::variables::param(stringify!($name), "", $start, $unit, $desc)
    };
    (@row $d:ident; derivative $name:ident; $unit:literal, $deps:expr, $desc:literal) => {
        $crate::fmi::variables::derivative(
            $crate::fmi::variables::variables!(@name derivative $name), $unit, $deps, $desc,
        )
    };
    // A state derivative is named after its state, `der(theta)`, as FMI's naming convention
    // and the Reference FMUs write it.
    (@name derivative $name:ident) => { concat!("der(", stringify!($name), ")") };
    (@name $kind:ident $name:ident) => { stringify!($name) };
    (@row $d:ident; param $name:ident;
        $head:ident $([$hi:literal])? $(. $seg:ident $([$i:literal])?)*, $unit:literal, $desc:literal
    ) => {
        $crate::fmi::variables::param(
            stringify!($name),
            $crate::fmi::variables::variables!(@path $head $([$hi])? $(. $seg $([$i])?)*),
            $d::DEFAULT.$head $([$hi])? $(. $seg $([$i])?)*,
            $unit,
            $desc,
        )
    };
    (@row $d:ident; flag $name:ident;
        $head:ident $([$hi:literal])? $(. $seg:ident $([$i:literal])?)*, $desc:literal
    ) => {
        $crate::fmi::variables::flag(
            stringify!($name),
            $crate::fmi::variables::variables!(@path $head $([$hi])? $(. $seg $([$i])?)*),
            $d::DEFAULT.$head $([$hi])? $(. $seg $([$i])?)*,
            $desc,
        )
    };
    (@row $d:ident; integer $name:ident;
        $head:ident $([$hi:literal])? $(. $seg:ident $([$i:literal])?)*,
        $min:literal, $max:literal, $desc:literal
    ) => {
        $crate::fmi::variables::integer(
            stringify!($name),
            $crate::fmi::variables::variables!(@path $head $([$hi])? $(. $seg $([$i])?)*),
            $d::DEFAULT.$head $([$hi])? $(. $seg $([$i])?)*,
            $min,
            $max,
            $desc,
        )
    };
    (@row $d:ident; choice $name:ident;
        $head:ident $([$hi:literal])? $(. $seg:ident $([$i:literal])?)*, $ty:expr, $desc:literal
    ) => {
        $crate::fmi::variables::choice(
            stringify!($name),
            $crate::fmi::variables::variables!(@path $head $([$hi])? $(. $seg $([$i])?)*),
            $ty,
            $d::DEFAULT.$head $([$hi])? $(. $seg $([$i])?)* as i32,
            $desc,
        )
    };
    // The path as the scenario files and `ParamError` spell it, `faults.rho_mean[0]`: built
    // piece by piece because stringify! of the whole would space the tokens as it likes.
    (@path $head:ident $([$hi:literal])? $(. $seg:ident $([$i:literal])?)*) => {
        concat!(
            stringify!($head) $(, "[", stringify!($hi), "]")?
            $(, ".", stringify!($seg) $(, "[", stringify!($i), "]")?)*
        )
    };
}
pub(crate) use variables;

/// The value reference of `name` in a table's names (`NAMES` of [`variables!`]) whose rows skip
/// `time_vr` ([`numbered`]). Called in a constant, a name the table lacks stops the build.
pub const fn position(names: &[&str], time_vr: u32, name: &str) -> u32 {
    let mut i = 0;
    while i < names.len() {
        if same(names[i], name) {
            return vr_at(i, time_vr);
        }
        i += 1;
    }
    panic!("the variable table has no variable of this name");
}

/// The value reference of the row at `position`: its position, or one more from `time_vr` on.
const fn vr_at(position: usize, time_vr: u32) -> u32 {
    let vr = position as u32;
    if vr < time_vr { vr } else { vr + 1 }
}

/// Stops the build when a table declares a name twice ([`position`] would find only the first).
pub const fn assert_unique(names: &[&str]) {
    let mut i = 0;
    while i < names.len() {
        let mut j = i + 1;
        while j < names.len() {
            if same(names[i], names[j]) {
                panic!("the variable table declares a name twice");
            }
            j += 1;
        }
        i += 1;
    }
}

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Gives each variable its position as value reference, skipping `time_vr`, the one FMI 3.0's
/// `time` holds. `time_vr` may not leave a hole past the last row.
pub const fn numbered<const N: usize>(time_vr: u32, mut vars: [Variable; N]) -> [Variable; N] {
    assert!(
        time_vr as usize <= N,
        "time's value reference is past the end of the table"
    );
    let mut i = 0;
    while i < N {
        vars[i].vr = vr_at(i, time_vr);
        i += 1;
    }
    vars
}

/// A Real fixed parameter bound to `path` in the core's parameter struct.
pub const fn param(
    name: &'static str,
    path: &'static str,
    start: f64,
    unit: &'static str,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        vr: 0,
        ty: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        start: Some(start),
        unit: if unit.is_empty() { None } else { Some(unit) },
        min: None,
        max: None,
        description,
        depends_on: &[],
        path,
    }
}

pub const fn flag(
    name: &'static str,
    path: &'static str,
    start: bool,
    description: &'static str,
) -> Variable {
    Variable {
        ty: VarType::Boolean,
        start: Some(if start { 1.0 } else { 0.0 }),
        ..param(name, path, 0.0, "", description)
    }
}

pub const fn integer(
    name: &'static str,
    path: &'static str,
    start: u32,
    min: i32,
    max: i32,
    description: &'static str,
) -> Variable {
    Variable {
        ty: VarType::Integer,
        min: Some(min as f64),
        max: Some(max as f64),
        ..param(name, path, start as f64, "", description)
    }
}

pub const fn choice(
    name: &'static str,
    path: &'static str,
    ty: &'static Enumeration,
    start: i32,
    description: &'static str,
) -> Variable {
    Variable {
        ty: VarType::Enumeration(ty),
        ..param(name, path, start as f64, "", description)
    }
}

pub const fn input(name: &'static str, unit: &'static str, description: &'static str) -> Variable {
    Variable {
        causality: Causality::Input,
        variability: Variability::Continuous,
        ..param(name, "", 0.0, unit, description)
    }
}

pub const fn output(
    name: &'static str,
    unit: &'static str,
    depends_on: &'static [u32],
    description: &'static str,
) -> Variable {
    Variable {
        causality: Causality::Output,
        variability: Variability::Continuous,
        start: None,
        depends_on,
        ..param(name, "", 0.0, unit, description)
    }
}

/// The derivative of a continuous state (Model Exchange), named `der(state)`.
pub const fn derivative(
    name: &'static str,
    unit: &'static str,
    depends_on: &'static [u32],
    description: &'static str,
) -> Variable {
    Variable {
        causality: Causality::Local,
        ..output(name, unit, depends_on, description)
    }
}

impl Variable {
    pub const fn min(self, min: f64) -> Self {
        Self {
            min: Some(min),
            ..self
        }
    }

    pub const fn max(self, max: f64) -> Self {
        Self {
            max: Some(max),
            ..self
        }
    }

    /// A Boolean or Integer output (variability discrete, no unit).
    pub const fn discrete(self, ty: VarType) -> Self {
        Self {
            ty,
            variability: Variability::Discrete,
            unit: None,
            ..self
        }
    }
}
