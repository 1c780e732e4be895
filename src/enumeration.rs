//! The enumerations of the interface, each declared once with [`declare!`]: the Rust enum, its
//! FMI item names, its C constants and their descriptions come from the one declaration, so the
//! core, the FMU `TypeDefinitions`, the C API, `include/crf.h` and the Python package cannot
//! disagree on a number. Pure Rust, no FFI: the C strings are only stored here.

use core::ffi::CStr;

/// One item of an [`Enumeration`].
#[derive(Debug, PartialEq, Eq)]
pub struct Item {
    /// The FMI item name (`AFTC`); lower-cased, the serde and scenario spelling.
    pub name: &'static str,
    pub value: i32,
    /// The C constant (`CRF_ALGORITHM_AFTC`); empty for an enumeration C does not see.
    pub c_name: &'static str,
    /// One line, for the FMI item, the C doc comment and the Rust variant.
    pub description: &'static str,
    name_c: &'static CStr,
    c_name_c: &'static CStr,
}

/// An enumeration as a table: what the FMI `SimpleType`, the C header and the C API's
/// `crf_enumeration_*` functions are made of.
#[derive(Debug, PartialEq, Eq)]
pub struct Enumeration {
    /// The FMI type name (`Algorithm`).
    pub name: &'static str,
    pub description: &'static str,
    /// The C type (`CrfAlgorithm`); empty for an enumeration C does not see.
    pub c_type: &'static str,
    pub items: &'static [Item],
    c_type_c: &'static CStr,
}

/// `s` without its terminating NUL, which it must have.
const fn c_str(s: &'static str) -> &'static CStr {
    match CStr::from_bytes_with_nul(s.as_bytes()) {
        Ok(c) => c,
        Err(_) => panic!("one NUL, at the end"),
    }
}

const fn text(c: &'static CStr) -> &'static str {
    match core::str::from_utf8(c.to_bytes()) {
        Ok(s) => s,
        Err(_) => panic!("UTF-8"),
    }
}

impl Item {
    /// The strings end in NUL (the macro appends it), so the C API hands out the same bytes.
    pub const fn new(
        name: &'static str,
        value: i32,
        c_name: &'static str,
        description: &'static str,
    ) -> Self {
        let (name_c, c_name_c) = (c_str(name), c_str(c_name));
        Self {
            name: text(name_c),
            value,
            c_name: text(c_name_c),
            description,
            name_c,
            c_name_c,
        }
    }

    pub fn name_c(&self) -> &'static CStr {
        self.name_c
    }

    pub fn c_name_c(&self) -> &'static CStr {
        self.c_name_c
    }
}

impl Enumeration {
    /// `c_type` ends in NUL, as [`Item::new`]'s strings.
    pub const fn new(
        name: &'static str,
        description: &'static str,
        c_type: &'static str,
        items: &'static [Item],
    ) -> Self {
        let c_type_c = c_str(c_type);
        Self {
            name,
            description,
            c_type: text(c_type_c),
            items,
            c_type_c,
        }
    }

    pub fn c_type_c(&self) -> &'static CStr {
        self.c_type_c
    }

    /// The item of number `value`.
    pub fn find(&self, value: i32) -> Option<&'static Item> {
        self.items.iter().find(|i| i.value == value)
    }

    /// The FMI name of the item of number `value`.
    pub fn item(&self, value: i32) -> Option<&'static str> {
        self.find(value).map(|i| i.name)
    }
}

/// `s` in ASCII lower case, as an array of its length (a `const` the macro turns into the
/// `&'static str` of `name()`).
pub const fn lower<const N: usize>(s: &str) -> [u8; N] {
    let b = s.as_bytes();
    let mut out = [0; N];
    let mut i = 0;
    while i < N {
        out[i] = b[i].to_ascii_lowercase();
        i += 1;
    }
    out
}

/// The `&str` of the bytes [`lower`] made (ASCII in, ASCII out).
pub const fn ascii(b: &'static [u8]) -> &'static str {
    match core::str::from_utf8(b) {
        Ok(s) => s,
        Err(_) => panic!("ASCII"),
    }
}

/// Declares an enumeration once. Per item: the Rust variant and its number, the FMI item name,
/// the C constant's stem (after the C prefix) and a one-line description. Generates the
/// `#[repr(i32)]` enum (the description is each variant's doc comment), `ALL`, `ENUMERATION`
/// (the [`Enumeration`] table), `item()`, `name()` (the lower-cased FMI name: the serde and
/// scenario spelling when the caller derives serde with `rename_all = "lowercase"`, which
/// `tests` below check), `from_value` and `from_name`. Without the `C` line the enumeration has
/// no C names (the log categories).
///
/// ```ignore
/// declare! {
///     #[derive(Serialize, Deserialize)]
///     #[serde(rename_all = "lowercase")]
///     pub enum Integrator: "Integrator", "The plant's fixed-step scheme";
///     C "CrfIntegrator", "CRF_INTEGRATOR_";
///     {
///         Rk6 = 1, "RK6", "RK6", "Butcher's sixth-order Runge-Kutta";
///         Rk4 = 2, "RK4", "RK4", "Classical fourth-order Runge-Kutta";
///     }
/// }
/// ```
macro_rules! declare {
    (
        $(#[$meta:meta])*
        $vis:vis enum $ty:ident: $fmi:literal, $desc:literal;
        C $cty:literal, $prefix:literal;
        { $( $v:ident = $val:literal, $name:literal, $stem:literal, $idesc:literal; )* }
    ) => {
        $crate::enumeration::declare!(@emit [$(#[$meta])*] $vis $ty, $fmi, $desc, $cty, $prefix;
            $( $v = $val, $name, $stem, $idesc; )*);
    };
    (
        $(#[$meta:meta])*
        $vis:vis enum $ty:ident: $fmi:literal, $desc:literal;
        { $( $v:ident = $val:literal, $name:literal, $idesc:literal; )* }
    ) => {
        $crate::enumeration::declare!(@emit [$(#[$meta])*] $vis $ty, $fmi, $desc, "", "";
            $( $v = $val, $name, "", $idesc; )*);
    };
    (
        @emit [$($meta:tt)*] $vis:vis $ty:ident, $fmi:literal, $desc:literal, $cty:literal,
        $prefix:literal; $( $v:ident = $val:literal, $name:literal, $stem:literal,
        $idesc:literal; )*
    ) => {
        $($meta)*
        #[repr(i32)]
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $ty {
            $( #[doc = $idesc] $v = $val, )*
        }

        impl $ty {
            pub const ALL: [$ty; [$(stringify!($v)),*].len()] = [$($ty::$v),*];

            pub const ENUMERATION: $crate::enumeration::Enumeration =
                $crate::enumeration::Enumeration::new(
                    $fmi,
                    $desc,
                    concat!($cty, "\0"),
                    &[$($crate::enumeration::Item::new(
                        concat!($name, "\0"),
                        $val,
                        concat!($prefix, $stem, "\0"),
                        $idesc,
                    )),*],
                );

            /// This variant's row of [`Self::ENUMERATION`].
            pub const fn item(self) -> &'static $crate::enumeration::Item {
                let items = Self::ENUMERATION.items;
                let mut i = 0;
                while items[i].value != self as i32 {
                    i += 1;
                }
                &items[i]
            }

            /// The lower-cased FMI item name (`aftc`).
            pub const fn name(self) -> &'static str {
                match self {
                    $($ty::$v => {
                        const LOWER: [u8; $name.len()] = $crate::enumeration::lower($name);
                        $crate::enumeration::ascii(&LOWER)
                    })*
                }
            }

            pub fn from_value(value: i32) -> Option<Self> {
                Self::ALL.into_iter().find(|x| *x as i32 == value)
            }

            /// By [`Self::name`], in any case.
            pub fn from_name(name: &str) -> Option<Self> {
                Self::ALL
                    .into_iter()
                    .find(|x| x.name().eq_ignore_ascii_case(name))
            }
        }
    };
}
pub(crate) use declare;

#[cfg(test)]
mod tests {
    use super::Enumeration;
    use crate::control::Algorithm;
    use crate::control::afftc::BarrierForm;
    use crate::control::aftc::PsiForm;
    use crate::robot::integrator::Integrator;

    /// `name()` is what serde writes and reads, for every item of the serde enumerations.
    #[test]
    fn name_is_the_serde_spelling() {
        fn check<T>(all: &[T], name: fn(&T) -> &'static str)
        where
            T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + core::fmt::Debug,
        {
            for x in all {
                let written = toml::Value::try_from(x).unwrap();
                assert_eq!(written.as_str(), Some(name(x)), "{x:?}");
                let read: T = toml::Value::String(name(x).to_string()).try_into().unwrap();
                assert_eq!(&read, x);
            }
        }
        check(&Algorithm::ALL, |x| x.name());
        check(&Integrator::ALL, |x| x.name());
        check(&PsiForm::ALL, |x| x.name());
        check(&BarrierForm::ALL, |x| x.name());
    }

    /// Each table has distinct numbers and names, and the Rust values are the table's.
    #[test]
    fn tables_are_consistent() {
        let tables: [(&Enumeration, Vec<i32>); 4] = [
            (
                &Algorithm::ENUMERATION,
                Algorithm::ALL.map(|x| x as i32).to_vec(),
            ),
            (
                &Integrator::ENUMERATION,
                Integrator::ALL.map(|x| x as i32).to_vec(),
            ),
            (
                &PsiForm::ENUMERATION,
                PsiForm::ALL.map(|x| x as i32).to_vec(),
            ),
            (
                &BarrierForm::ENUMERATION,
                BarrierForm::ALL.map(|x| x as i32).to_vec(),
            ),
        ];
        for (e, values) in tables {
            let table: Vec<i32> = e.items.iter().map(|i| i.value).collect();
            assert_eq!(table, values, "{}", e.name);
            for (k, a) in e.items.iter().enumerate() {
                for b in &e.items[k + 1..] {
                    assert!(a.value != b.value && a.name != b.name && a.c_name != b.c_name);
                }
                assert!(a.c_name.starts_with("CRF_") && !a.description.is_empty());
            }
        }
        assert_eq!(Algorithm::from_name("AfFtC"), Some(Algorithm::Afftc));
        assert_eq!(Algorithm::from_value(2), Some(Algorithm::Pid));
        assert_eq!(Algorithm::from_value(0), None);
        assert_eq!(PsiForm::P3.item().c_name, "CRF_PSI_P3");
    }
}
