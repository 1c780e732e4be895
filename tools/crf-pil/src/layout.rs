//! The bytes of a `#[repr(C)]` C API struct as the C compiler lays it out, written from its
//! serde fields: each scalar at the next multiple of its size, each struct aligned to 8 at both
//! ends (every struct of the controller's parameters holds an f64). Serde rather than a byte
//! view of the value, because the padding of a Rust value is uninitialised and may not be read;
//! here it is zero. The caller checks the length against `size_of` and the firmware's sizeof.

use serde::Serialize;
use serde::ser::{self, Impossible};

#[derive(Debug)]
pub struct Error(String);

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for Error {}
impl ser::Error for Error {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        Error(msg.to_string())
    }
}

pub fn c_bytes<T: Serialize>(value: &T) -> Result<Vec<u8>, Error> {
    let mut w = Writer(Vec::new());
    value.serialize(&mut w)?;
    Ok(w.0)
}

struct Writer(Vec<u8>);

impl Writer {
    fn align(&mut self, to: usize) {
        while !self.0.len().is_multiple_of(to) {
            self.0.push(0);
        }
    }
    fn put(&mut self, bytes: &[u8]) {
        self.align(bytes.len());
        self.0.extend_from_slice(bytes);
    }
}

fn unsupported<T>(what: &str) -> Result<T, Error> {
    Err(Error(format!("{what} has no C layout here")))
}

impl ser::Serializer for &mut Writer {
    type Ok = ();
    type Error = Error;
    type SerializeSeq = Impossible<(), Error>;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Impossible<(), Error>;
    type SerializeTupleVariant = Impossible<(), Error>;
    type SerializeMap = Impossible<(), Error>;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<(), Error>;

    fn serialize_i32(self, v: i32) -> Result<(), Error> {
        self.put(&v.to_le_bytes());
        Ok(())
    }
    fn serialize_u32(self, v: u32) -> Result<(), Error> {
        self.put(&v.to_le_bytes());
        Ok(())
    }
    fn serialize_f64(self, v: f64) -> Result<(), Error> {
        self.put(&v.to_le_bytes());
        Ok(())
    }
    fn serialize_u64(self, v: u64) -> Result<(), Error> {
        self.put(&v.to_le_bytes());
        Ok(())
    }
    fn serialize_i64(self, v: i64) -> Result<(), Error> {
        self.put(&v.to_le_bytes());
        Ok(())
    }
    fn serialize_bool(self, _: bool) -> Result<(), Error> {
        unsupported("bool")
    }
    fn serialize_i8(self, _: i8) -> Result<(), Error> {
        unsupported("i8")
    }
    fn serialize_i16(self, _: i16) -> Result<(), Error> {
        unsupported("i16")
    }
    fn serialize_u8(self, _: u8) -> Result<(), Error> {
        unsupported("u8")
    }
    fn serialize_u16(self, _: u16) -> Result<(), Error> {
        unsupported("u16")
    }
    fn serialize_f32(self, _: f32) -> Result<(), Error> {
        unsupported("f32")
    }
    fn serialize_char(self, _: char) -> Result<(), Error> {
        unsupported("char")
    }
    fn serialize_str(self, _: &str) -> Result<(), Error> {
        unsupported("str")
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), Error> {
        unsupported("bytes")
    }
    fn serialize_none(self) -> Result<(), Error> {
        unsupported("Option")
    }
    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<(), Error> {
        unsupported("Option")
    }
    fn serialize_unit(self) -> Result<(), Error> {
        unsupported("()")
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Error> {
        unsupported("unit struct")
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Error> {
        unsupported("enum")
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), Error> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<(), Error> {
        unsupported("enum")
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, Error> {
        unsupported("sequence")
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, Error> {
        Ok(self)
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, Error> {
        unsupported("tuple struct")
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, Error> {
        unsupported("enum")
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, Error> {
        unsupported("map")
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Error> {
        self.align(8);
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, Error> {
        unsupported("enum")
    }
}

impl ser::SerializeTuple for &mut Writer {
    type Ok = ();
    type Error = Error;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, v: &T) -> Result<(), Error> {
        v.serialize(&mut **self)
    }
    fn end(self) -> Result<(), Error> {
        Ok(())
    }
}

impl ser::SerializeStruct for &mut Writer {
    type Ok = ();
    type Error = Error;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        _: &'static str,
        v: &T,
    ) -> Result<(), Error> {
        v.serialize(&mut **self)
    }
    fn end(self) -> Result<(), Error> {
        self.align(8);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crf::capi::CrfControllerParams;
    use std::mem::{offset_of, size_of};

    fn f64_at(b: &[u8], at: usize) -> f64 {
        f64::from_le_bytes(b[at..at + 8].try_into().unwrap())
    }

    /// Each probed field, set to a value found nowhere else, lands at the offset the Rust
    /// compiler gives the `#[repr(C)]` struct (the C layout).
    #[test]
    fn fields_land_at_the_repr_c_offsets() {
        let mut p = CrfControllerParams::from(&crf::control::ControllerParams::default());
        p.algorithm = 0x1234_5678;
        p.aftc.psi_quadratic = 1234.5;
        p.aftc.limit[1] = -77.25;
        p.pid.anti_windup = 0x0BAD_CAFE;
        p.afftc.barrier = 0x0DEF_ACED;
        p.output_limit.max[1] = 98.125;
        p.reference.phi.omega = 3.75e-3;
        let b = c_bytes(&p).unwrap();
        assert_eq!(b.len(), size_of::<CrfControllerParams>());
        let i32_at = |at: usize| i32::from_le_bytes(b[at..at + 4].try_into().unwrap());
        assert_eq!(
            i32_at(offset_of!(CrfControllerParams, algorithm)),
            0x1234_5678
        );
        assert_eq!(
            f64_at(&b, offset_of!(CrfControllerParams, aftc.psi_quadratic)),
            1234.5
        );
        assert_eq!(
            f64_at(&b, offset_of!(CrfControllerParams, aftc.limit) + 8),
            -77.25
        );
        assert_eq!(
            i32_at(offset_of!(CrfControllerParams, pid.anti_windup)),
            0x0BAD_CAFE
        );
        assert_eq!(
            i32_at(offset_of!(CrfControllerParams, afftc.barrier)),
            0x0DEF_ACED
        );
        assert_eq!(
            f64_at(&b, offset_of!(CrfControllerParams, output_limit.max) + 8),
            98.125
        );
        assert_eq!(
            f64_at(&b, offset_of!(CrfControllerParams, reference.phi.omega)),
            3.75e-3
        );
    }
}
