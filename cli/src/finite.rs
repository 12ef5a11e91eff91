//! The last line of defence of every front end: no output may carry a
//! non-finite number. [`first_non_finite`] walks any serializable value (a
//! report, before it is written as JSON, where serde would silently write
//! `null` for NaN) and [`non_finite_in_text`] scans text (tables, CSV) for
//! the `NaN` and `inf` that Rust's float formatting writes.

use serde::ser::{self, Serialize};
use std::fmt;

/// The path (`scenarios[3].mean_power_kw`) and value of the first
/// non-finite float in `value`, or `None` when every float is finite.
pub fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Option<(String, f64)> {
    let mut check = Check { path: Vec::new() };
    match value.serialize(&mut check) {
        Ok(()) => None,
        Err(Found(path, v)) => Some((path, v)),
    }
}

/// The 1-based line and the word of the first `NaN`, `inf` or `-inf` in
/// `text` that stands as a number (not inside a word such as `info`); a
/// unit written right after the number (`NaN%`, `infms`, `NaNkW`) still
/// counts.
pub fn non_finite_in_text(text: &str) -> Option<(usize, String)> {
    const UNITS: [&str; 7] = ["", "%", "ms", "s", "kW", "km", "m"];
    for (n, line) in text.lines().enumerate() {
        for word in line.split(|c: char| c.is_whitespace() || ",;:=()[]{}|\"'`".contains(c)) {
            let w = word.trim_start_matches(['+', '-']);
            let number = ["NaN", "nan", "inf", "infinity", "Infinity"]
                .iter()
                .any(|bad| w.strip_prefix(bad).is_some_and(|unit| UNITS.contains(&unit)));
            if number {
                return Some((n + 1, word.to_string()));
            }
        }
    }
    None
}

/// The first non-finite float found, with its path.
#[derive(Debug)]
struct Found(String, f64);

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}", self.0, self.1)
    }
}

impl std::error::Error for Found {}

impl ser::Error for Found {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Found(msg.to_string(), f64::NAN)
    }
}

struct Check {
    path: Vec<String>,
}

impl Check {
    fn float(&mut self, v: f64) -> Result<(), Found> {
        if v.is_finite() {
            Ok(())
        } else {
            Err(Found(self.path.concat().trim_start_matches('.').to_string(), v))
        }
    }

    fn at<T: Serialize + ?Sized>(&mut self, key: String, value: &T) -> Result<(), Found> {
        self.path.push(key);
        let r = value.serialize(&mut *self);
        self.path.pop();
        r
    }
}

/// Every compound type serializes its elements through the same checker,
/// keeping an element index or field name on the path.
struct Compound<'a> {
    check: &'a mut Check,
    index: usize,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        let key = format!("[{}]", self.index);
        self.index += 1;
        self.check.at(key, value)
    }
}

macro_rules! ok {
    ($($name:ident($($t:ty),*)),*) => { $(fn $name(self, $(_: $t),*) -> Result<(), Found> { Ok(()) })* };
}

/// The serializer's methods that start a compound value: each checks its
/// elements through a [`Compound`] from index 0.
macro_rules! compound {
    ($($name:ident($($t:ty),*) -> $kind:ident),*) => {
        $(fn $name(self, $(_: $t),*) -> Result<Self::$kind, Found> { Ok(Compound { check: self, index: 0 }) })*
    };
}

impl<'a> ser::Serializer for &'a mut Check {
    type Ok = ();
    type Error = Found;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    ok!(
        serialize_bool(bool),
        serialize_i8(i8),
        serialize_i16(i16),
        serialize_i32(i32),
        serialize_i64(i64),
        serialize_u8(u8),
        serialize_u16(u16),
        serialize_u32(u32),
        serialize_u64(u64),
        serialize_char(char),
        serialize_str(&str),
        serialize_bytes(&[u8]),
        serialize_none(),
        serialize_unit(),
        serialize_unit_struct(&'static str),
        serialize_unit_variant(&'static str, u32, &'static str)
    );

    fn serialize_f32(self, v: f32) -> Result<(), Found> {
        self.float(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Found> {
        self.float(v)
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, value: &T) -> Result<(), Found> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Found> {
        self.at(format!(".{variant}"), value)
    }

    compound!(
        serialize_seq(Option<usize>) -> SerializeSeq,
        serialize_tuple(usize) -> SerializeTuple,
        serialize_tuple_struct(&'static str, usize) -> SerializeTupleStruct,
        serialize_tuple_variant(&'static str, u32, &'static str, usize) -> SerializeTupleVariant,
        serialize_map(Option<usize>) -> SerializeMap,
        serialize_struct(&'static str, usize) -> SerializeStruct,
        serialize_struct_variant(&'static str, u32, &'static str, usize) -> SerializeStructVariant
    );
}

macro_rules! elements {
    ($($trait:ident: $method:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
                self.element(value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    )*};
}
elements!(SerializeSeq: serialize_element, SerializeTuple: serialize_element,
          SerializeTupleStruct: serialize_field, SerializeTupleVariant: serialize_field);

impl ser::SerializeMap for Compound<'_> {
    type Ok = ();
    type Error = Found;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Found> {
        // Keys are checked too (a float key would be written as text).
        key.serialize(&mut *self.check)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Found> {
        self.element(value)
    }
    fn end(self) -> Result<(), Found> {
        Ok(())
    }
}

macro_rules! fields {
    ($($trait:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = ();
            type Error = Found;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, value: &T) -> Result<(), Found> {
                self.check.at(format!(".{key}"), value)
            }
            fn end(self) -> Result<(), Found> {
                Ok(())
            }
        }
    )*};
}
fields!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Inner {
        x: f64,
        alpha: Option<f64>,
    }

    #[derive(serde::Serialize)]
    struct Outer {
        name: &'static str,
        rows: Vec<Inner>,
        pair: (f64, f32),
    }

    #[test]
    fn finds_the_path_of_a_non_finite_float() {
        let good = Outer { name: "nan", rows: vec![Inner { x: 1.0, alpha: None }], pair: (0.0, 1.0) };
        assert_eq!(first_non_finite(&good), None);
        let bad =
            Outer { rows: vec![Inner { x: 1.0, alpha: Some(0.5) }, Inner { x: 2.0, alpha: Some(f64::NAN) }], ..good };
        let (path, v) = first_non_finite(&bad).unwrap();
        assert_eq!(path, "rows[1].alpha");
        assert!(v.is_nan());
        let inf = Outer { rows: vec![], pair: (1.0, f32::NEG_INFINITY), name: "" };
        assert_eq!(first_non_finite(&inf), Some(("pair[1]".to_string(), f64::NEG_INFINITY)));
        assert_eq!(first_non_finite(&vec![1.0, f64::INFINITY]), Some(("[1]".to_string(), f64::INFINITY)));
    }

    #[test]
    fn finds_non_finite_numbers_in_text_but_not_words() {
        assert_eq!(non_finite_in_text("a: 1.0 kW\ninfo infeasible nano Nancy, 0.5"), None);
        assert_eq!(non_finite_in_text("x\nmean net power NaN kW"), Some((2, "NaN".into())));
        assert_eq!(non_finite_in_text("1,2,-inf\n"), Some((1, "-inf".into())));
        assert_eq!(non_finite_in_text("gap (NaN%)"), Some((1, "NaN%".into())));
        assert_eq!(non_finite_in_text("solve infms"), Some((1, "infms".into())));
        assert_eq!(non_finite_in_text(&format!("{}", f64::INFINITY)), Some((1, "inf".into())));
    }
}
