//! The C API's parameter structs (`CrfControllerParams`, `CrfPlantParams` and every struct inside
//! them) against the core's (`ControllerParams`, `PlantParams`), leaf by leaf through their serde
//! trees: both sides have the same fields, and each conversion carries every value to the field
//! of the same name. cbindgen cannot see structs a macro generates, so the mirrors stay written
//! out in src/capi/ and this test is what keeps them in step with the core.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Debug;

use serde::Serialize;
use serde::de::DeserializeOwned;
use toml::Value;

use crf::capi::{CrfControllerParams, CrfPlantParams};
use crf::control::ControllerParams;
use crf::params::ParamError;
use crf::robot::PlantParams;

/// The leaf kinds (core, C) that differ on purpose; every other leaf has the same kind on both
/// sides. Both are `int32_t` in C because a C caller can store any bit pattern there: an int32 is
/// checked by `to_core`, while a Rust `bool` or enum holding an unlisted value is undefined
/// behaviour.
const KINDS: [(&str, &str, &str); 2] = [
    ("boolean", "integer", "a flag: 0 or 1"),
    (
        "string",
        "integer",
        "an enumeration: the value of its Crf* constant",
    ),
];

/// Values a discrete (flag or enumeration) C field is set to: the header's constants for these
/// fields lie in 1..=3, the rest of the range must be rejected.
const DISCRETE: std::ops::RangeInclusive<i64> = -1..=8;

type Leaves = BTreeMap<String, Value>;

fn kind(v: &Value) -> &'static str {
    v.type_str()
}

/// Every leaf of `v` by its path as scenario files and parameter errors spell it
/// (`aftc.k2[0]`, `disturbance.theta[1].omega`).
fn walk(v: &Value, path: &str, out: &mut Leaves) {
    let join = |k: &str| {
        if path.is_empty() {
            k.to_owned()
        } else {
            format!("{path}.{k}")
        }
    };
    match v {
        Value::Table(t) => t.iter().for_each(|(k, v)| walk(v, &join(k), out)),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, v)| walk(v, &format!("{path}[{i}]"), out)),
        _ => {
            out.insert(path.to_owned(), v.clone());
        }
    }
}

fn tree<T: Serialize>(x: &T) -> Value {
    Value::try_from(x).expect("parameter structs serialise")
}

fn leaves<T: Serialize>(x: &T) -> Leaves {
    let mut out = Leaves::new();
    walk(&tree(x), "", &mut out);
    out
}

fn leaf_mut<'a>(mut v: &'a mut Value, path: &str) -> &'a mut Value {
    for part in path.split('.') {
        let (name, index) = match part.split_once('[') {
            Some((name, i)) => (
                name,
                Some(i.trim_end_matches(']').parse::<usize>().unwrap()),
            ),
            None => (part, None),
        };
        v = v
            .get_mut(name)
            .unwrap_or_else(|| panic!("no {name} in {path}"));
        if let Some(i) = index {
            v = v.get_mut(i).unwrap_or_else(|| panic!("no [{i}] in {path}"));
        }
    }
    v
}

fn with_leaf<T: Serialize + DeserializeOwned>(x: &T, path: &str, leaf: Value) -> T {
    let mut t = tree(x);
    *leaf_mut(&mut t, path) = leaf;
    t.try_into().expect("a leaf of its own kind deserialises")
}

/// Paths whose leaves differ between `a` and `b`.
fn changed(a: &Leaves, b: &Leaves) -> Vec<String> {
    a.iter()
        .filter(|(k, v)| b.get(*k) != Some(v))
        .map(|(k, _)| k.clone())
        .collect()
}

/// The checks, for one core struct and its mirror.
fn check<Core, C>(
    prefix: &str,
    default: Core,
    to_c: impl Fn(&Core) -> C,
    to_core: impl Fn(C) -> Result<Core, ParamError>,
) where
    Core: Serialize + DeserializeOwned + PartialEq + Debug,
    C: Serialize + DeserializeOwned + PartialEq + Debug + Copy,
{
    // The same fields on both sides, each leaf of the same kind or of a declared pair of kinds.
    let (core, c) = (leaves(&default), leaves(&to_c(&default)));
    let (core_keys, c_keys): (BTreeSet<_>, BTreeSet<_>) =
        (core.keys().collect(), c.keys().collect());
    assert_eq!(
        (
            core_keys.difference(&c_keys).collect::<Vec<_>>(),
            c_keys.difference(&core_keys).collect::<Vec<_>>()
        ),
        (vec![], vec![]),
        "{prefix}: (fields only in the core, fields only in the C struct)"
    );
    for (k, v) in &core {
        let pair = (kind(v), kind(&c[k]));
        assert!(
            pair.0 == pair.1 || KINDS.iter().any(|(a, b, _)| (*a, *b) == pair),
            "{prefix}.{k}: {} in the core, {} in C, a pair KINDS does not declare",
            pair.0,
            pair.1
        );
    }

    // A distinct value at every numeric leaf: a conversion that drops a field (or fills it from
    // a default) or swaps two shows as a leaf that moved or did not arrive.
    let mut t = tree(&default);
    for (i, (k, v)) in core.iter().enumerate() {
        let distinct = match v {
            Value::Float(_) => Value::Float(1.0 + i as f64 / 64.0),
            Value::Integer(_) => Value::Integer(100 + i as i64),
            _ => continue,
        };
        *leaf_mut(&mut t, k) = distinct;
    }
    let filled: Core = t.try_into().unwrap();
    let core = leaves(&filled);
    let c_struct = to_c(&filled);
    let c = leaves(&c_struct);
    for (k, v) in &core {
        match (v, &c[k]) {
            (Value::Boolean(b), Value::Integer(n)) => {
                assert_eq!(*n, i64::from(*b), "{prefix}.{k}: flag in C")
            }
            (Value::String(_), Value::Integer(_)) => {} // the discrete checks below
            (v, w) => assert_eq!(w, v, "{prefix}.{k}: C field against the core's"),
        }
    }
    let back = leaves(&to_core(c_struct).unwrap());
    assert_eq!(
        changed(&core, &back),
        Vec::<String>::new(),
        "{prefix}: fields that core -> C -> core does not bring back"
    );

    // Every discrete C field, set to each value of DISCRETE: a value `to_core` takes changes the
    // core leaf of that name and no other, and comes back unchanged; any other value is rejected
    // in the name of that field.
    for (k, v) in core.iter().filter(|(k, v)| kind(v) != kind(&c[*k])) {
        let mut taken = BTreeMap::new();
        for n in DISCRETE {
            let set = with_leaf(&c_struct, k, Value::Integer(n));
            match to_core(set) {
                Ok(p) => {
                    let now = leaves(&p);
                    let moved = changed(&core, &now);
                    assert!(
                        moved.iter().all(|x| x == k),
                        "{prefix}.{k} = {n} reached the core as {moved:?}"
                    );
                    assert_eq!(
                        changed(&leaves(&set), &leaves(&to_c(&p))),
                        Vec::<String>::new(),
                        "{prefix}.{k} = {n}: fields that C -> core -> C does not bring back"
                    );
                    taken.insert(n, now[k].clone());
                }
                Err(e) => assert_eq!(e.field, format!("{prefix}.{k}"), "{prefix}.{k} = {n}: {e}"),
            }
        }
        let values: BTreeSet<_> = taken.values().map(|v| v.to_string()).collect();
        if matches!(v, Value::Boolean(_)) {
            let expected = BTreeMap::from([(0, Value::Boolean(false)), (1, Value::Boolean(true))]);
            assert_eq!(taken, expected, "{prefix}.{k}: the flag's values");
        } else {
            assert!(
                taken.len() >= 2 && values.len() == taken.len(),
                "{prefix}.{k}: each accepted value a different variant, got {taken:?}"
            );
        }
    }
}

#[test]
fn controller_params_mirror_the_core_field_by_field() {
    check(
        "controller",
        ControllerParams::default(),
        |p| CrfControllerParams::from(p),
        CrfControllerParams::to_core,
    );
}

#[test]
fn plant_params_mirror_the_core_field_by_field() {
    check(
        "plant",
        PlantParams::default(),
        |p| CrfPlantParams::from(p),
        CrfPlantParams::to_core,
    );
}
