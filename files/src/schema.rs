//! JSON Schema of the checked file values, for the schema of the file formats. The checks the
//! readers make are stated as schema bounds where JSON Schema can say them: every range of
//! [`crate::values`] is a `minimum` (or `exclusiveMinimum`) and a `maximum`.

use std::borrow::Cow;

use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};

use crate::values::{Accel, AngleDeg, AtLeastOne, Finite, LimitDeg, Margin, NonNegative, Positive, Speed, Vec3};

macro_rules! ranged_schema {
    ($($name:ident),*) => {$(
        impl JsonSchema for $name {
            fn schema_name() -> Cow<'static, str> {
                stringify!($name).into()
            }
            fn json_schema(_: &mut SchemaGenerator) -> Schema {
                if $name::MIN_EXCLUSIVE {
                    json_schema!({
                        "type": "number", "exclusiveMinimum": $name::MIN, "maximum": $name::MAX,
                        "description": $name::EXPECTED
                    })
                } else {
                    json_schema!({
                        "type": "number", "minimum": $name::MIN, "maximum": $name::MAX,
                        "description": $name::EXPECTED
                    })
                }
            }
        }
    )*};
}

ranged_schema!(Positive, NonNegative, Finite, AngleDeg, LimitDeg, Margin, Speed, Accel);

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
            "type": "array", "items": { "type": "number", "minimum": Finite::MIN, "maximum": Finite::MAX },
            "minItems": 3, "maxItems": 3,
            "description": "[x, y, z], each from -10000 to 10000"
        })
    }
}
