//! The time base: every time inside is a whole number of ticks of the control period, kept as an
//! integer; seconds and decimals are derived from it, never accumulated.
//!
//! The period is held as an integer number of nanoseconds, so a tick's time is the exact decimal
//! `tick · period_ns / 10⁹`. [`ControlPeriod::seconds`] converts it with one correctly rounded
//! division: the `f64` is the nearest double to that decimal, which the shortest round-trip
//! printing (Rust's `{}`, serde_json) prints as exactly that decimal (`0.35`, `50.94`), where
//! `35.0 * 0.01` would print `0.35000000000000003`.

use super::TimingError;

/// A count of control periods from the start of a schedule.
pub type Tick = u64;

/// The control period: a whole, positive number of nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ControlPeriod {
    ns: u64,
}

/// How far (in nanoseconds, relative) a period given in seconds may be from a whole number of
/// nanoseconds: only the rounding of the decimal to a double.
const NS_ROUNDING: f64 = 1e-6;
/// How far (in ticks) a time computed by floating point may be from a tick and still be on it:
/// rounding noise only, far below any real difference of times.
const ON_TICK: f64 = 1e-9;

impl ControlPeriod {
    /// The period of `ns` nanoseconds; `None` for 0.
    pub const fn from_nanos(ns: u64) -> Option<Self> {
        if ns == 0 {
            None
        } else {
            Some(Self { ns })
        }
    }

    /// The period of `seconds` s: positive, finite, a whole number of nanoseconds (to the
    /// rounding of the decimal it was written as).
    pub fn from_seconds(seconds: f64) -> Result<Self, TimingError> {
        let bad = |what: &str| TimingError::BadSettings(format!("the control period {seconds} s {what}"));
        if !(seconds.is_finite() && seconds > 0.0) {
            return Err(bad("must be positive and finite"));
        }
        let ns = seconds * 1e9;
        let whole = ns.round();
        if whole < 1.0 || whole > u32::MAX as f64 || (ns - whole).abs() > NS_ROUNDING * whole.max(1.0) {
            return Err(bad("must be a whole number of nanoseconds, from 1 ns to about 4 s"));
        }
        Ok(Self { ns: whole as u64 })
    }

    /// The period in nanoseconds.
    pub fn nanos(self) -> u64 {
        self.ns
    }

    /// The period in seconds (the nearest double).
    pub fn as_seconds(self) -> f64 {
        self.seconds(1)
    }

    /// Nanoseconds from the start to `tick` (exact; saturates past 2^64 ns, some 584 years).
    pub fn nanos_at(self, tick: Tick) -> u64 {
        tick.saturating_mul(self.ns)
    }

    /// The time of `tick` in seconds: the nearest double to the exact decimal (one correctly
    /// rounded division of integers that are exact in an `f64` below 2^53 ns, 104 days).
    pub fn seconds(self, tick: Tick) -> f64 {
        self.nanos_at(tick) as f64 / 1e9
    }

    /// Decimals needed to print every tick's time exactly (0.01 s: 2; 1 s: 0; 0.0125 s: 4).
    pub fn decimals(self) -> usize {
        let mut d = 9;
        let mut ns = self.ns;
        while d > 0 && ns % 10 == 0 {
            ns /= 10;
            d -= 1;
        }
        d
    }

    /// The exact decimal of `tick`'s time with [`Self::decimals`] decimals, by integer
    /// arithmetic (0.01 s: tick 35 is `0.35`, tick 100 is `1.00`).
    pub fn format(self, tick: Tick) -> String {
        let ns = self.nanos_at(tick);
        let d = self.decimals();
        let whole = ns / 1_000_000_000;
        if d == 0 {
            return whole.to_string();
        }
        let frac = (ns % 1_000_000_000) / 10u64.pow(9 - d as u32);
        format!("{whole}.{frac:0d$}")
    }

    /// The sum of durations that are whole ticks, summed as ticks (each its nearest), as exact
    /// seconds: summing their `f64`s would add rounding noise (0.35 + 0.01 + …).
    pub fn total(self, durations: impl IntoIterator<Item = f64>) -> f64 {
        self.seconds(durations.into_iter().filter_map(|d| self.nearest(d)).sum())
    }

    /// Ticks from 0 to `seconds`, as a real number (may be negative or not whole).
    fn ticks_f64(self, seconds: f64) -> f64 {
        seconds * 1e9 / self.ns as f64
    }

    /// The tick nearest to `seconds` (a reader's snap: any time within half a tick of a tick
    /// is that tick); `None` for a non-finite or negative time farther than half a tick from 0.
    pub fn nearest(self, seconds: f64) -> Option<Tick> {
        let x = self.ticks_f64(seconds);
        if !x.is_finite() || x < -0.5 || x > u64::MAX as f64 {
            return None;
        }
        Some(x.round().max(0.0) as Tick)
    }

    /// The tick `seconds` is on, when it is one up to floating-point rounding; `None` otherwise
    /// (for times the program computed itself, which must be on ticks).
    pub fn exact(self, seconds: f64) -> Option<Tick> {
        let x = self.ticks_f64(seconds);
        let k = self.nearest(seconds)?;
        ((x - k as f64).abs() <= ON_TICK * (k as f64).max(1.0)).then_some(k)
    }

    /// The fewest whole ticks that last at least `seconds` (≥ 0); a duration that is a whole
    /// number of ticks up to rounding noise gets exactly that number, no extra tick.
    pub fn ceil(self, seconds: f64) -> Option<Tick> {
        if let Some(k) = self.exact(seconds) {
            return Some(k);
        }
        let x = self.ticks_f64(seconds);
        (x.is_finite() && x >= 0.0 && x < u64::MAX as f64).then(|| x.ceil() as Tick)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn centi() -> ControlPeriod {
        ControlPeriod::from_seconds(0.01).unwrap()
    }

    #[test]
    fn seconds_print_as_the_exact_decimal() {
        let p = centi();
        assert_eq!(p.nanos(), 10_000_000);
        // The naive product prints with rounding noise; the tick's time does not.
        assert_eq!(format!("{}", 35.0 * 0.01), "0.35000000000000003");
        assert_eq!(format!("{}", p.seconds(35)), "0.35");
        assert_eq!(format!("{}", p.seconds(5094)), "50.94");
        for k in 0..20_000u64 {
            // The expected decimal by integer formatting, trailing zeros dropped as `{}` does.
            let text = format!("{}.{:02}", k / 100, k % 100);
            let text = text.trim_end_matches('0').trim_end_matches('.');
            assert_eq!(format!("{}", p.seconds(k)), text, "tick {k}");
            assert_eq!(p.format(k), format!("{}.{:02}", k / 100, k % 100));
        }
    }

    #[test]
    fn period_must_be_whole_nanoseconds() {
        assert!(ControlPeriod::from_seconds(0.0).is_err());
        assert!(ControlPeriod::from_seconds(-0.01).is_err());
        assert!(ControlPeriod::from_seconds(f64::NAN).is_err());
        assert!(ControlPeriod::from_seconds(1.5e-9).is_err());
        assert_eq!(ControlPeriod::from_seconds(0.0125).unwrap().decimals(), 4);
        assert_eq!(ControlPeriod::from_seconds(1.0).unwrap().format(3), "3");
        assert_eq!(ControlPeriod::from_seconds(0.0125).unwrap().format(3), "0.0375");
    }

    #[test]
    fn snapping_and_rounding_up() {
        let p = centi();
        assert_eq!(p.nearest(0.354), Some(35));
        assert_eq!(p.nearest(0.356), Some(36));
        assert_eq!(p.nearest(-0.004), Some(0));
        assert_eq!(p.nearest(-0.006), None);
        assert_eq!(p.exact(35.0 * 0.01), Some(35));
        assert_eq!(p.exact(0.354), None);
        // A whole number of ticks up to noise: no extra tick.
        assert_eq!(p.ceil(0.35000000000000003), Some(35));
        assert_eq!(p.ceil(0.3500001), Some(36));
        assert_eq!(p.ceil(0.0), Some(0));
        assert_eq!((0.1 + 0.2).to_string(), "0.30000000000000004");
        assert_eq!(p.total([0.1, 0.2]).to_string(), "0.3");
    }
}
