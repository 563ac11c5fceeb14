//! Linear axes: a value range mapped onto a pixel range, with ticks at nice numbers (1, 2 or
//! 5 × 10^k) and their labels. Shared with `workspace --plot` (`src/commands/workspace/plot.rs`).

/// A tick step of 1, 2 or 5 × 10^k giving about `target` intervals over `span` (at most
/// `target`, so the labels keep at least `pixels / target` apart).
pub fn tick_step(span: f64, target: f64) -> f64 {
    let raw = span / target;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].into_iter().map(|m| m * magnitude).find(|s| *s >= raw);
    step.unwrap_or(10.0 * magnitude)
}

/// `value` with as many decimals as `step` needs, never "-0".
pub fn tick_label(value: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let value = if value.abs() < 1e-9 * step { 0.0 } else { value };
    format!("{value:.decimals$}")
}

/// Values `lo..=hi` mapped linearly onto pixels `px_lo..=px_hi` (`px_hi < px_lo` for a vertical
/// axis, whose pixels grow downward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub px_lo: f64,
    pub px_hi: f64,
}

impl Axis {
    /// The axis over `[lo, hi]`; an empty or non-finite range becomes `[lo − 1, lo + 1]` (or
    /// `[-1, 1]`), so that the map stays finite.
    pub fn new(lo: f64, hi: f64, px_lo: f64, px_hi: f64) -> Self {
        let (lo, hi) = match (lo.is_finite(), hi.is_finite()) {
            (true, true) if hi > lo => (lo, hi),
            (true, _) => (lo - 1.0, lo + 1.0),
            _ => (-1.0, 1.0),
        };
        Self { lo, hi, px_lo, px_hi }
    }

    /// The pixel of `v`.
    pub fn px(&self, v: f64) -> f64 {
        self.px_lo + (v - self.lo) / (self.hi - self.lo) * (self.px_hi - self.px_lo)
    }

    /// `v` clamped into the axis's range first (for values beyond it, drawn at the edge).
    pub fn px_clamped(&self, v: f64) -> f64 {
        self.px(v.clamp(self.lo, self.hi))
    }

    /// The ticks inside the range at a step giving at most one per `min_gap` pixels, with the
    /// step.
    pub fn ticks(&self, min_gap: f64) -> (Vec<f64>, f64) {
        let pixels = (self.px_hi - self.px_lo).abs();
        let step = tick_step(self.hi - self.lo, (pixels / min_gap).floor().max(1.0));
        let mut out = Vec::new();
        let mut k = (self.lo / step - 1e-9).ceil();
        while k * step <= self.hi + 1e-9 * step {
            out.push(k * step);
            k += 1.0;
        }
        (out, step)
    }
}

/// The smallest and largest finite value, padded by `pad` of the span (at least `min_pad`).
pub fn padded_range(values: impl Iterator<Item = f64>, pad: f64, min_pad: f64) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return (-1.0, 1.0);
    }
    let p = (pad * (hi - lo)).max(min_pad);
    (lo - p, hi + p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_steps_are_one_two_five() {
        assert_eq!(tick_step(100.0, 5.0), 20.0);
        assert_eq!(tick_step(240.0, 6.0), 50.0);
        assert_eq!(tick_step(7.0, 6.0), 2.0);
        assert_eq!(tick_label(-0.0, 20.0), "0");
        assert_eq!(tick_label(2.5, 0.5), "2.5");
    }

    #[test]
    fn ticks_lie_in_the_range_and_keep_the_gap() {
        // 0..52.76 s over 766 px, one tick per 70 px at most: 10 intervals allowed, raw step
        // 5.276 s, so the step is 10 s: 0, 10, ..., 50.
        let a = Axis::new(0.0, 52.76, 64.0, 830.0);
        let (ticks, step) = a.ticks(70.0);
        assert_eq!(step, 10.0);
        assert_eq!(ticks, [0.0, 10.0, 20.0, 30.0, 40.0, 50.0]);
        // A vertical axis: pixels grow downward.
        let v = Axis::new(-12.0, 31.0, 300.0, 100.0);
        assert_eq!(v.px(-12.0), 300.0);
        assert_eq!(v.px(31.0), 100.0);
        let (ticks, step) = v.ticks(28.0);
        assert_eq!(step, 10.0); // 200 px / 28 → 7 intervals, raw 6.14
        assert_eq!(ticks, [-10.0, 0.0, 10.0, 20.0, 30.0]);
        assert_eq!(v.px_clamped(1e9), 100.0);
    }

    #[test]
    fn degenerate_ranges_stay_finite() {
        let a = Axis::new(5.0, 5.0, 0.0, 10.0);
        assert_eq!((a.lo, a.hi), (4.0, 6.0));
        assert_eq!(Axis::new(f64::NAN, 1.0, 0.0, 1.0).lo, -1.0);
        assert_eq!(padded_range([1.0, f64::INFINITY, 3.0].into_iter(), 0.05, 1.0), (0.0, 4.0));
        assert_eq!(padded_range(std::iter::empty(), 0.05, 1.0), (-1.0, 1.0));
    }
}
