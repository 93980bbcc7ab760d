//! A number field as written in a robot or scenario file: a number, or a
//! string holding an expression ([`crate::expr`]) or a keyword the field allows.

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;

/// A number field as written: a number or an expression (also used by the
/// scenario files, which share the expression syntax).
#[derive(Clone, Debug, PartialEq)]
pub enum Scalar {
    /// A YAML number.
    Number(f64),
    /// A string: an expression, or a keyword the field allows.
    Text(String),
}

impl<'de> Deserialize<'de> for Scalar {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ScalarVisitor;
        impl Visitor<'_> for ScalarVisitor {
            type Value = Scalar;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or an expression such as `pi/2` or `l1 + 0.01`")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Scalar, E> {
                Ok(Scalar::Number(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Scalar, E> {
                Ok(Scalar::Number(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Scalar, E> {
                Ok(Scalar::Number(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Scalar, E> {
                Ok(Scalar::Text(v.to_string()))
            }
        }
        deserializer.deserialize_any(ScalarVisitor)
    }
}
