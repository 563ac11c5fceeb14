//! JSON Schema of the checked file values, for the schema of the file formats. The checks the
//! readers make are stated as schema bounds where JSON Schema can say them.

use std::borrow::Cow;

use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};

use crate::values::{AtLeastOne, Finite, LimitDeg, NonNegative, Positive, Vec3};

impl JsonSchema for Positive {
    fn schema_name() -> Cow<'static, str> {
        "Positive".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "type": "number", "exclusiveMinimum": 0.0, "description": "a positive number" })
    }
}

impl JsonSchema for NonNegative {
    fn schema_name() -> Cow<'static, str> {
        "NonNegative".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "type": "number", "minimum": 0.0, "description": "a number ≥ 0" })
    }
}

impl JsonSchema for Finite {
    fn schema_name() -> Cow<'static, str> {
        "Finite".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "type": "number", "description": "a finite number" })
    }
}

impl JsonSchema for LimitDeg {
    fn schema_name() -> Cow<'static, str> {
        "LimitDeg".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "type": "number", "exclusiveMinimum": 0.0, "exclusiveMaximum": 180.0,
            "description": "an angle limit in degrees between 0 and 180 (exclusive)"
        })
    }
}

impl JsonSchema for AtLeastOne {
    fn schema_name() -> Cow<'static, str> {
        "AtLeastOne".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "type": "integer", "minimum": 1, "description": "a whole number ≥ 1" })
    }
}

impl JsonSchema for Vec3 {
    fn schema_name() -> Cow<'static, str> {
        "Vec3".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "type": "array", "items": { "type": "number" }, "minItems": 3, "maxItems": 3,
            "description": "[x, y, z]"
        })
    }
}
