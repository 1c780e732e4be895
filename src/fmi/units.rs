//! Units of the variables, with their SI base-unit exponents for `UnitDefinitions`.
//! Forces are force-equivalent generalised forces (docs/model.md §3), hence plain N.

/// Exponents of kg, m, s and rad.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BaseUnit {
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub rad: i8,
}

const fn u(kg: i8, m: i8, s: i8, rad: i8) -> BaseUnit {
    BaseUnit { kg, m, s, rad }
}

pub const UNITS: &[(&str, BaseUnit)] = &[
    ("1/N", u(-1, -1, 2, 0)),
    ("1/rad", u(0, 0, 0, -1)),
    ("1/s", u(0, 0, -1, 0)),
    ("1/s2", u(0, 0, -2, 0)),
    ("N", u(1, 1, -2, 0)),
    ("N.s/rad", u(1, 1, -1, -1)),
    ("N.s2/rad2", u(1, 1, 0, -2)),
    ("N/(rad.s)", u(1, 1, -3, -1)),
    ("N/rad", u(1, 1, -2, -1)),
    ("Pa", u(1, -1, -2, 0)),
    ("kg", u(1, 0, 0, 0)),
    ("kg.m2", u(1, 2, 0, 0)),
    ("kg/m3", u(1, -3, 0, 0)),
    ("m", u(0, 1, 0, 0)),
    ("m/s2", u(0, 1, -2, 0)),
    ("rad", u(0, 0, 0, 1)),
    ("rad/s", u(0, 0, -1, 1)),
    ("rad/s2", u(0, 0, -2, 1)),
    ("rad2/s3", u(0, 0, -3, 2)),
    ("s", u(0, 0, 1, 0)),
    ("s/rad", u(0, 0, 1, -1)),
];

pub fn lookup(name: &str) -> Option<BaseUnit> {
    UNITS.iter().find(|(n, _)| *n == name).map(|(_, b)| *b)
}
