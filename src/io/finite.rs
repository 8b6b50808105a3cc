//! The last guard before results reach stdout: every number of a
//! serialisable value is checked finite, and the first that is not is named
//! by its path (JSON would silently print it as `null`).

use crate::error::{Error, Result};
use serde::Serialize;
use serde::ser::{self, Impossible};
use std::fmt;

/// Ok when every f32/f64 inside `value` is finite; otherwise an internal error
/// naming `what` and the path of the first non-finite number.
pub fn ensure_finite_value<T: Serialize + ?Sized>(what: &str, value: &T) -> Result<()> {
    let mut w = Walker { path: Vec::new() };
    match value.serialize(&mut w) {
        Ok(()) => Ok(()),
        Err(Found(m)) => Err(Error::internal(format!(
            "{what}: {m} is not finite; it is not printed"
        ))),
    }
}

#[derive(Debug)]
struct Found(String);

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for Found {}
impl ser::Error for Found {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Found(msg.to_string())
    }
}

struct Walker {
    path: Vec<String>,
}

impl Walker {
    fn float(&self, v: f64) -> std::result::Result<(), Found> {
        if v.is_finite() {
            Ok(())
        } else {
            let p = if self.path.is_empty() {
                "value".to_string()
            } else {
                self.path.join(".")
            };
            Err(Found(format!("{p} = {v}")))
        }
    }
    fn nested<T: Serialize + ?Sized>(
        &mut self,
        key: String,
        v: &T,
    ) -> std::result::Result<(), Found> {
        self.path.push(key);
        let r = v.serialize(&mut *self);
        self.path.pop();
        r
    }
}

type R = std::result::Result<(), Found>;

macro_rules! ignore {
    ($($f:ident: $t:ty),*) => { $(fn $f(self, _: $t) -> R { Ok(()) })* };
}

impl<'a> ser::Serializer for &'a mut Walker {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8]);
    fn serialize_f32(self, v: f32) -> R {
        self.float(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> R {
        self.float(v)
    }
    fn serialize_none(self) -> R {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> R {
        v.serialize(self)
    }
    fn serialize_unit(self) -> R {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> R {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> R {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, v: &T) -> R {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> R {
        self.nested(variant.to_string(), v)
    }
    fn serialize_seq(self, _: Option<usize>) -> std::result::Result<Compound<'a>, Found> {
        Ok(Compound { w: self, index: 0 })
    }
    fn serialize_tuple(self, _: usize) -> std::result::Result<Compound<'a>, Found> {
        Ok(Compound { w: self, index: 0 })
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'a>, Found> {
        Ok(Compound { w: self, index: 0 })
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'a>, Found> {
        Ok(Compound { w: self, index: 0 })
    }
    fn serialize_map(self, _: Option<usize>) -> std::result::Result<Compound<'a>, Found> {
        Ok(Compound { w: self, index: 0 })
    }
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'a>, Found> {
        Ok(Compound { w: self, index: 0 })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Compound<'a>, Found> {
        Ok(Compound { w: self, index: 0 })
    }
}

struct Compound<'a> {
    w: &'a mut Walker,
    index: usize,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> R {
        let k = format!("[{}]", self.index);
        self.index += 1;
        self.w.nested(k, v)
    }
}

macro_rules! seq_like {
    ($($tr:ident :: $f:ident),*) => {$(
        impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn $f<T: Serialize + ?Sized>(&mut self, v: &T) -> R {
                self.element(v)
            }
            fn end(self) -> R {
                Ok(())
            }
        }
    )*};
}
seq_like!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

macro_rules! struct_like {
    ($($tr:ident),*) => {$(
        impl ser::$tr for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> R {
                self.w.nested(key.to_string(), v)
            }
            fn end(self) -> R {
                Ok(())
            }
        }
    )*};
}
struct_like!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> R {
        let k = key.serialize(KeyName).unwrap_or_else(|_| "?".into());
        self.w.path.push(k);
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> R {
        let r = v.serialize(&mut *self.w);
        self.w.path.pop();
        r
    }
    fn end(self) -> R {
        Ok(())
    }
}

/// A map key as text (strings and integers; anything else is "?").
struct KeyName;

macro_rules! key_display {
    ($($f:ident: $t:ty),*) => { $(fn $f(self, v: $t) -> std::result::Result<String, Found> { Ok(v.to_string()) })* };
}

impl ser::Serializer for KeyName {
    type Ok = String;
    type Error = Found;
    type SerializeSeq = Impossible<String, Found>;
    type SerializeTuple = Impossible<String, Found>;
    type SerializeTupleStruct = Impossible<String, Found>;
    type SerializeTupleVariant = Impossible<String, Found>;
    type SerializeMap = Impossible<String, Found>;
    type SerializeStruct = Impossible<String, Found>;
    type SerializeStructVariant = Impossible<String, Found>;
    key_display!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_f32: f32, serialize_f64: f64, serialize_char: char,
        serialize_str: &str);
    fn serialize_bytes(self, _: &[u8]) -> std::result::Result<String, Found> {
        Err(Found("?".into()))
    }
    fn serialize_none(self) -> std::result::Result<String, Found> {
        Err(Found("?".into()))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> std::result::Result<String, Found> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> std::result::Result<String, Found> {
        Err(Found("?".into()))
    }
    fn serialize_unit_struct(self, n: &'static str) -> std::result::Result<String, Found> {
        Ok(n.into())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        v: &'static str,
    ) -> std::result::Result<String, Found> {
        Ok(v.into())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> std::result::Result<String, Found> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> std::result::Result<String, Found> {
        Err(Found("?".into()))
    }
    fn serialize_seq(self, _: Option<usize>) -> std::result::Result<Self::SerializeSeq, Found> {
        Err(Found("?".into()))
    }
    fn serialize_tuple(self, _: usize) -> std::result::Result<Self::SerializeTuple, Found> {
        Err(Found("?".into()))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Self::SerializeTupleStruct, Found> {
        Err(Found("?".into()))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Self::SerializeTupleVariant, Found> {
        Err(Found("?".into()))
    }
    fn serialize_map(self, _: Option<usize>) -> std::result::Result<Self::SerializeMap, Found> {
        Err(Found("?".into()))
    }
    fn serialize_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Self::SerializeStruct, Found> {
        Err(Found("?".into()))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> std::result::Result<Self::SerializeStructVariant, Found> {
        Err(Found("?".into()))
    }
}

#[cfg(test)]
mod tests {
    use super::ensure_finite_value;
    use std::collections::BTreeMap;

    #[test]
    fn names_the_first_non_finite_number() {
        assert!(ensure_finite_value("x", &vec![1.0, 2.0]).is_ok());
        assert!(ensure_finite_value("x", &Some(f64::NAN)).is_err());
        let mut m = BTreeMap::new();
        m.insert("asr", vec![0.5, f64::INFINITY]);
        let e = ensure_finite_value("solve", &m).unwrap_err().to_string();
        assert!(e.contains("asr.[1] = inf"), "{e}");
        assert!(ensure_finite_value("x", &(1u64, None::<f64>, "a")).is_ok());
    }
}
