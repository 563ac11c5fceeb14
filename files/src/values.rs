//! Checked values for user files. Each rejects a bad value while it is being read, so the YAML
//! reader reports the error at the value's line and column.
//!
//! Every number has a range that means something physically (scenes/README.md, "Ranges"): a
//! value far outside what the robot, its stage or a room can be is a typing error, and is
//! refused here rather than ending as an overflow, an `internal` error or a blame on a derived
//! field far from the typo.

use std::fmt;

use serde::{Deserialize, Deserializer};

/// The largest length or coordinate a file may give (mm): 10 m, larger than any room the
/// robot works in and 25 times the clinic stage's travel.
pub const MAX_MM: f64 = 10_000.0;

/// The smallest positive length (mm): 1 µm, below every tolerance the planner resolves.
pub const MIN_POSITIVE_MM: f64 = 0.001;

macro_rules! checked_f64 {
    ($(#[$doc:meta])* $name:ident, $min:expr, $min_open:expr, $max:expr, $expected:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, PartialOrd, serde::Serialize)]
        #[serde(transparent)]
        pub struct $name(pub f64);

        impl $name {
            /// The smallest value accepted (exclusive when [`Self::MIN_EXCLUSIVE`]).
            pub const MIN: f64 = $min;
            /// Whether [`Self::MIN`] itself is refused.
            pub const MIN_EXCLUSIVE: bool = $min_open;
            /// The largest value accepted.
            pub const MAX: f64 = $max;
            /// What the reader expects, as the error and the schema say it.
            pub const EXPECTED: &'static str = $expected;

            /// Whether `v` is in the range.
            pub fn accepts(v: f64) -> bool {
                let above = if Self::MIN_EXCLUSIVE { v > Self::MIN } else { v >= Self::MIN };
                v.is_finite() && above && v <= Self::MAX
            }
        }

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let v = f64::deserialize(d)?;
                if Self::accepts(v) {
                    Ok(Self(v))
                } else {
                    Err(serde::de::Error::custom(format_args!(concat!("expected ", $expected, ", got {}"), Shown(v))))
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

/// A number as an error message shows it: short even when huge or tiny (`1e300`, not 301
/// digits).
#[derive(Debug, Clone, Copy)]
pub struct Shown(pub f64);

impl fmt::Display for Shown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v != 0.0 && v.is_finite() && !(1e-4..1e7).contains(&v.abs()) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

checked_f64!(
    /// A length that must be positive (mm), from 1 µm to 10 m.
    Positive, MIN_POSITIVE_MM, false, MAX_MM, "a positive number from 0.001 to 10000"
);
checked_f64!(
    /// A length that may be zero but not negative (mm), at most 10 m.
    NonNegative, 0.0, false, MAX_MM, "a number from 0 to 10000"
);
checked_f64!(
    /// A coordinate or signed length (mm) within 10 m of the origin.
    Finite, -MAX_MM, false, MAX_MM, "a number from -10000 to 10000"
);
checked_f64!(
    /// A signed angle in degrees, at most one turn either way.
    AngleDeg, -360.0, false, 360.0, "an angle in degrees from -360 to 360"
);
checked_f64!(
    /// A bending limit in degrees, in (0, 180).
    LimitDeg, 0.0, true, 179.999_999, "an angle limit in degrees between 0 and 180 (exclusive)"
);
checked_f64!(
    /// The clearance kept from every obstacle (mm): at most 50 mm, beyond which the swab could
    /// not enter a mouth (about 45 mm open) at all.
    Margin, 0.0, false, 50.0, "a margin in mm from 0 to 50"
);
checked_f64!(
    /// A drive's (stage's or cable's) top speed (mm/s): from 1 mm/s (slower, one motion takes
    /// minutes) to 1000 mm/s (no stepper drive near a face goes faster).
    Speed, 1.0, false, 1000.0, "a speed in mm/s from 1 to 1000"
);
checked_f64!(
    /// A drive's acceleration limit (mm/s²): from 1 to 10 000 (about 1 g).
    Accel, 1.0, false, 10_000.0, "an acceleration in mm/s^2 from 1 to 10000"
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

/// Three coordinates `[x, y, z]`, each within ±10 000 (mm, or degrees for `rpy_deg`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, serde::Serialize)]
#[serde(transparent)]
pub struct Vec3(pub [Finite; 3]);

impl Vec3 {
    pub fn to_vector(self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(self.0[0].0, self.0[1].0, self.0[2].0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_hold_at_their_ends() {
        assert!(Positive::accepts(0.001) && Positive::accepts(10_000.0));
        assert!(!Positive::accepts(0.0009) && !Positive::accepts(10_000.1) && !Positive::accepts(1e300));
        assert!(Margin::accepts(0.0) && Margin::accepts(50.0) && !Margin::accepts(1e308));
        assert!(Speed::accepts(1.0) && !Speed::accepts(1e-300) && !Speed::accepts(f64::NAN));
        assert!(!LimitDeg::accepts(0.0) && LimitDeg::accepts(85.0) && !LimitDeg::accepts(180.0));
        assert!(Finite::accepts(-10_000.0) && !Finite::accepts(-10_000.5));
    }

    #[test]
    fn huge_values_are_shown_short() {
        assert_eq!(Shown(1e300).to_string(), "1e300");
        assert_eq!(Shown(1e-300).to_string(), "1e-300");
        assert_eq!(Shown(12.5).to_string(), "12.5");
        let e = serde_yaml::from_str::<Margin>("1e308").unwrap_err().to_string();
        assert!(e.starts_with("expected a margin in mm from 0 to 50, got 1e308"), "{e}");
    }
}
