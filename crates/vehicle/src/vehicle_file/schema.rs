//! The key schema of a serde type, read off its `Deserialize` impl: every table (struct) with its
//! keys, and which keys are `Option`s. Nothing is written by hand, so a field added to
//! [`crate::VehicleParams`] or any of its parts is known here without a change.
//!
//! A tracing deserializer hands the type's `Deserialize` impl a dummy value of whatever it asks
//! for: a struct's field list is recorded; an `Option` is recorded as optional and traced as
//! `Some`; a sequence is traced with one element (path `name[]`); an enum with its first variant.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::forward_to_deserialize_any;

/// Tables by path (`""` the top level, `hull`, `stations[]`, `stations[].damper`) with their keys.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Schema {
    pub tables: BTreeMap<String, Vec<&'static str>>,
    /// Paths (`gun`, `stations[].preload`) of the keys that are `Option`s.
    pub optional: BTreeSet<String>,
}

impl Schema {
    /// The schema of `T`; `None` if its `Deserialize` impl wants something the tracer cannot give
    /// (then the loader falls back to serde's own checks).
    pub fn of<T: serde::de::DeserializeOwned>() -> Option<Schema> {
        let mut schema = Schema::default();
        T::deserialize(Tracer { path: String::new(), schema: &mut schema }).ok()?;
        Some(schema)
    }
}

/// Joins a table path and a key (`""` + `hull` = `hull`).
pub fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

#[derive(Debug)]
pub struct TraceError(String);

impl fmt::Display for TraceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for TraceError {}

impl de::Error for TraceError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        TraceError(msg.to_string())
    }
}

struct Tracer<'a> {
    path: String,
    schema: &'a mut Schema,
}

impl<'de> Deserializer<'de> for Tracer<'_> {
    type Error = TraceError;

    fn deserialize_any<V: Visitor<'de>>(self, _visitor: V) -> Result<V::Value, TraceError> {
        Err(TraceError(format!("{}: self-describing value, no schema", self.path)))
    }
    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_bool(false)
    }
    fn deserialize_i8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_i8(0)
    }
    fn deserialize_i16<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_i16(0)
    }
    fn deserialize_i32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_i32(0)
    }
    fn deserialize_i64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_i64(0)
    }
    fn deserialize_u8<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_u8(0)
    }
    fn deserialize_u16<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_u16(0)
    }
    fn deserialize_u32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_u32(0)
    }
    fn deserialize_u64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_u64(0)
    }
    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_f32(0.0)
    }
    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_f64(0.0)
    }
    fn deserialize_char<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_char('x')
    }
    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_str("x")
    }
    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_str("x")
    }
    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        self.schema.optional.insert(self.path.clone());
        visitor.visit_some(self)
    }
    fn deserialize_unit<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_unit()
    }
    fn deserialize_unit_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, TraceError> {
        visitor.visit_unit()
    }
    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        visitor: V,
    ) -> Result<V::Value, TraceError> {
        visitor.visit_newtype_struct(self)
    }
    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        let path = format!("{}[]", self.path);
        visitor.visit_seq(Elements { path, left: 1, schema: self.schema })
    }
    fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, TraceError> {
        let path = format!("{}[]", self.path);
        visitor.visit_seq(Elements { path, left: len, schema: self.schema })
    }
    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        len: usize,
        visitor: V,
    ) -> Result<V::Value, TraceError> {
        self.deserialize_tuple(len, visitor)
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, TraceError> {
        self.schema.tables.insert(self.path.clone(), fields.to_vec());
        visitor.visit_map(Fields { path: self.path, fields, next: 0, schema: self.schema })
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        variants: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, TraceError> {
        // a plain (unit-variant) enum is a string key: traced as its first variant
        let first =
            variants.first().ok_or_else(|| TraceError(format!("{}: an enum without variants", self.path)))?;
        visitor.visit_enum(de::IntoDeserializer::<TraceError>::into_deserializer(*first))
    }
    fn deserialize_identifier<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_str("x")
    }
    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, TraceError> {
        visitor.visit_unit()
    }

    forward_to_deserialize_any! { bytes byte_buf map }
}

struct Elements<'a> {
    path: String,
    left: usize,
    schema: &'a mut Schema,
}

impl<'de> SeqAccess<'de> for Elements<'_> {
    type Error = TraceError;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, TraceError> {
        if self.left == 0 {
            return Ok(None);
        }
        self.left -= 1;
        seed.deserialize(Tracer { path: self.path.clone(), schema: &mut *self.schema }).map(Some)
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.left)
    }
}

struct Fields<'a> {
    path: String,
    fields: &'static [&'static str],
    next: usize,
    schema: &'a mut Schema,
}

impl<'de> MapAccess<'de> for Fields<'_> {
    type Error = TraceError;

    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Result<Option<K::Value>, TraceError> {
        let Some(field) = self.fields.get(self.next) else { return Ok(None) };
        seed.deserialize(de::value::StrDeserializer::<TraceError>::new(field)).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, TraceError> {
        let field = self.fields[self.next];
        self.next += 1;
        seed.deserialize(Tracer { path: join(&self.path, field), schema: &mut *self.schema })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vehicle_schema_has_every_table_and_the_options() {
        let s = Schema::of::<crate::VehicleParams>().expect("traceable");
        assert!(s.tables[""].contains(&"stations") && s.tables[""].contains(&"gun"));
        assert!(s.tables["stations[]"].contains(&"torsion_stiffness"));
        assert_eq!(s.tables["stations[].bump_stop"], ["clearance", "stiffness", "progressive"]);
        assert!(s.tables.contains_key("stations[].damper"));
        assert!(s.tables.contains_key("gun") && s.tables.contains_key("engine"));
        let optional: Vec<&str> = s.optional.iter().map(String::as_str).collect();
        assert_eq!(
            optional,
            [
                "engine",
                "gun",
                "stations[].damper",
                "stations[].preload",
                "tensioner.right_preload",
                "top_run"
            ]
        );
    }
}
