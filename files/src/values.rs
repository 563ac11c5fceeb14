//! Checked values for user files. Each rejects a bad value while it is being read, so the YAML
//! reader reports the error at the value's line and column.

use std::fmt;

use serde::{Deserialize, Deserializer};

macro_rules! checked_f64 {
    ($(#[$doc:meta])* $name:ident, $ok:expr, $expected:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, PartialOrd, serde::Serialize)]
        #[serde(transparent)]
        pub struct $name(pub f64);

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let v = f64::deserialize(d)?;
                let ok: fn(f64) -> bool = $ok;
                if ok(v) {
                    Ok(Self(v))
                } else {
                    Err(serde::de::Error::custom(format_args!(concat!("expected ", $expected, ", got {}"), v)))
                }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                self.0.fmt(f)
            }
        }
    };
}

checked_f64!(
    /// A length that must be positive (mm).
    Positive, |v| v.is_finite() && v > 0.0, "a positive number"
);
checked_f64!(
    /// A length that may be zero but not negative (mm).
    NonNegative, |v| v.is_finite() && v >= 0.0, "a number ≥ 0"
);
checked_f64!(
    /// Any finite number.
    Finite, |v| v.is_finite(), "a finite number"
);
checked_f64!(
    /// A bending limit in degrees, in (0, 180).
    LimitDeg, |v| v.is_finite() && v > 0.0 && v < 180.0, "an angle limit in degrees between 0 and 180 (exclusive)"
);

/// A whole number ≥ 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(transparent)]
pub struct AtLeastOne(pub u32);

impl<'de> Deserialize<'de> for AtLeastOne {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = u32::deserialize(d)?;
        if v >= 1 {
            Ok(Self(v))
        } else {
            Err(serde::de::Error::custom("expected a whole number ≥ 1, got 0"))
        }
    }
}

/// Three finite numbers `[x, y, z]`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, serde::Serialize)]
#[serde(transparent)]
pub struct Vec3(pub [Finite; 3]);

impl Vec3 {
    pub fn to_vector(self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(self.0[0].0, self.0[1].0, self.0[2].0)
    }
}
