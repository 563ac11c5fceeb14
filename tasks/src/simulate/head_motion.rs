//! The simulated patient's head: where it truly is at every tick, as an offset from the head the
//! plan was made for (in that head's frame).
//!
//! - A random walk of position and angle, per axis white noise through two first-order stages
//!   of time constant `sway_tau_s` (an Ornstein–Uhlenbeck process, then a low-pass of the same
//!   time constant), scaled to the standard deviation `sway_mm`, `sway_deg`, drawn on the
//!   ticks. The second stage is what makes it a head: a plain Ornstein–Uhlenbeck process has no
//!   speed (drawn at 100 Hz with 2 mm and 1 s it moves 0.28 mm per axis per tick, an RMS of
//!   28 mm/s per axis that grows as the tick shrinks); this one moves at an RMS speed of
//!   `sway_mm / sway_tau_s` per axis (2 mm/s, 2°/s) whatever the tick, and has the same
//!   deviation and time constant.
//! - A few jerks: a displacement of 10–20 mm in a uniformly random direction, at 50–100 mm/s,
//!   lasting at least 0.15 s (a linear ramp), after which the head stays where it went.
//!
//! - In one run of every `mouth_closing_every` (those whose seed is one less than a multiple of
//!   it), the mouth closing: by up to `mouth_closing_mm`
//!   (uniform), at 10–20 mm/s (the incisal edges' approach), once, starting between 1 s and the
//!   procedure's end less 1 s; each jaw moves by half of it (the head model opens the mouth
//!   symmetrically about the head frame).
//!
//! Randomness: one ChaCha8 stream per run seed (the closing from its own stream of that seed,
//! so that the walk and the jerks are those of the runs drawn before it was simulated), floats built from the raw 64-bit words (as the
//! sweep's patients are), normal draws by Box–Muller, so a run depends on its seed only.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How the head moves.
#[derive(Debug, Clone)]
pub struct HeadMotionSettings {
    pub sway_mm: f64,
    pub sway_deg: f64,
    pub sway_tau_s: f64,
    /// How many jerks a run has, inclusive.
    pub jerks: (u32, u32),
    pub jerk_mm: (f64, f64),
    pub jerk_speed_mm_s: (f64, f64),
    pub jerk_min_s: f64,
    /// One run in this many closes its mouth (0: none).
    pub mouth_closing_every: u64,
    /// The most it closes (mm).
    pub mouth_closing_mm: f64,
    pub mouth_closing_speed_mm_s: (f64, f64),
}

impl Default for HeadMotionSettings {
    fn default() -> Self {
        Self {
            sway_mm: 2.0,
            sway_deg: 2.0,
            sway_tau_s: 1.0,
            jerks: (2, 4),
            jerk_mm: (10.0, 20.0),
            jerk_speed_mm_s: (50.0, 100.0),
            jerk_min_s: 0.15,
            mouth_closing_every: 10,
            mouth_closing_mm: 10.0,
            mouth_closing_speed_mm_s: (10.0, 20.0),
        }
    }
}

/// A jerk: from `t0` for `duration` s, `displacement` mm (head frame) added linearly.
#[derive(Debug, Clone, PartialEq)]
pub struct Jerk {
    pub t0: f64,
    pub duration: f64,
    pub displacement: Vector3<f64>,
}

/// The mouth closing: from `t0` for `duration` s, by `mm` (linearly).
#[derive(Debug, Clone, PartialEq)]
pub struct MouthClosing {
    pub t0: f64,
    pub duration: f64,
    pub mm: f64,
}

/// The head's true offset at every tick: `planned_head_from_true_head`; and how far the mouth
/// has closed.
#[derive(Debug, Clone)]
pub struct HeadMotion {
    pub period: f64,
    pub offsets: Vec<Isometry3<f64>>,
    pub jerks: Vec<Jerk>,
    pub closing: Option<MouthClosing>,
}

impl HeadMotion {
    /// `ticks` ticks of `period` s from the run's `seed`, the jerks starting between 1 s and
    /// `duration` − 1 s (the procedure's length; the ticks may run longer, for a retry).
    pub fn draw(seed: u64, ticks: usize, period: f64, duration: f64, s: &HeadMotionSettings) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut uniform = move || (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        // Jerks first, so that the walk's draws do not depend on how many there are.
        let n = s.jerks.0 + ((uniform() * f64::from(s.jerks.1 - s.jerks.0 + 1)) as u32).min(s.jerks.1 - s.jerks.0);
        let mut jerks = Vec::new();
        for _ in 0..n {
            let t0 = 1.0 + uniform() * (duration - 2.0).max(0.0);
            let size = s.jerk_mm.0 + uniform() * (s.jerk_mm.1 - s.jerk_mm.0);
            let speed = s.jerk_speed_mm_s.0 + uniform() * (s.jerk_speed_mm_s.1 - s.jerk_speed_mm_s.0);
            // Uniform on the sphere: z uniform in [-1, 1], azimuth uniform.
            let z = 2.0 * uniform() - 1.0;
            let phi = std::f64::consts::TAU * uniform();
            let r = (1.0 - z * z).max(0.0).sqrt();
            let dir = Vector3::new(r * phi.cos(), r * phi.sin(), z);
            jerks.push(Jerk { t0, duration: (size / speed).max(s.jerk_min_s), displacement: dir * size });
        }
        jerks.sort_by(|a, b| a.t0.total_cmp(&b.t0));
        let decay = (-period / s.sway_tau_s).exp();
        let kick = (1.0 - decay * decay).sqrt();
        let mut normal = move || {
            let (u1, u2) = (uniform().max(1e-300), uniform());
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        };
        // Two equal first-order stages pass half the first one's variance: its deviation is
        // √2 times the walk's.
        let (mut first, mut walk) = ([0.0f64; 6], [0.0f64; 6]);
        let sd = [s.sway_mm, s.sway_mm, s.sway_mm, s.sway_deg, s.sway_deg, s.sway_deg];
        let mut offsets = Vec::with_capacity(ticks);
        for k in 0..ticks {
            let t = k as f64 * period;
            for ((f, w), sd) in first.iter_mut().zip(walk.iter_mut()).zip(sd) {
                *w += (*f - *w) * (1.0 - decay);
                *f = *f * decay + std::f64::consts::SQRT_2 * sd * kick * normal();
            }
            let jerked: Vector3<f64> = jerks
                .iter()
                .map(|j| j.displacement * ((t - j.t0) / j.duration).clamp(0.0, 1.0))
                .fold(Vector3::zeros(), |a, b| a + b);
            let p = Vector3::new(walk[0], walk[1], walk[2]) + jerked;
            let r = UnitQuaternion::from_euler_angles(walk[3].to_radians(), walk[4].to_radians(), walk[5].to_radians());
            offsets.push(Isometry3::from_parts(Translation3::from(p), r));
        }
        let closing =
            (s.mouth_closing_every > 0 && seed % s.mouth_closing_every == s.mouth_closing_every - 1).then(|| {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                rng.set_stream(1);
                let mut uniform = move || (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
                let t0 = 1.0 + uniform() * (duration - 2.0).max(0.0);
                let mm = s.mouth_closing_mm * (1.0 - uniform()); // (0, max]
                let speed = s.mouth_closing_speed_mm_s.0
                    + uniform() * (s.mouth_closing_speed_mm_s.1 - s.mouth_closing_speed_mm_s.0);
                MouthClosing { t0, duration: mm / speed, mm }
            });
        Self { period, offsets, jerks, closing }
    }

    /// How far the mouth has closed at `t` (mm, ≥ 0).
    pub fn closed_by(&self, t: f64) -> f64 {
        self.closing.as_ref().map_or(0.0, |c| c.mm * ((t - c.t0) / c.duration).clamp(0.0, 1.0))
    }

    /// The offset at time `t` (s), the last one past the end.
    pub fn at(&self, t: f64) -> Isometry3<f64> {
        let k = ((t / self.period).round().max(0.0) as usize).min(self.offsets.len().saturating_sub(1));
        self.offsets.get(k).copied().unwrap_or_else(Isometry3::identity)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The walk's deviation and speed against the continuous process's, worked by hand: white
    /// noise through two first-order stages of time constant τ has the variance of the first
    /// stage's halved and a speed variance of σ²/τ² (the integrals of the spectrum
    /// 2σ₁²τ/(1+ω²τ²)² without and with ω²); so σ = 2 mm gives 2 mm/s, per axis, and 2° gives
    /// 2°/s. A plain Ornstein–Uhlenbeck walk at 100 Hz would show about 28 mm/s.
    #[test]
    fn the_walk_has_its_deviation_and_a_heads_speed() {
        let s = HeadMotionSettings { jerks: (0, 0), mouth_closing_every: 0, ..Default::default() };
        let (period, ticks) = (0.01, 400_000);
        let m = HeadMotion::draw(3, ticks, period, 10.0, &s);
        let skip = 1000; // 10 s to forget the start at 0
        let n = (ticks - skip) as f64;
        for axis in 0..3 {
            let x: Vec<f64> = m.offsets[skip..].iter().map(|o| o.translation.vector[axis]).collect();
            let mean = x.iter().sum::<f64>() / n;
            let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
            let speed = (x.windows(2).map(|w| ((w[1] - w[0]) / period).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            assert!((sd - 2.0).abs() < 0.2, "axis {axis}: deviation {sd} mm");
            assert!((speed - 2.0).abs() < 0.1, "axis {axis}: RMS speed {speed} mm/s");
        }
        let turn: Vec<f64> = m.offsets[skip..].iter().map(|o| o.rotation.angle().to_degrees()).collect();
        let rate = (turn.windows(2).map(|w| ((w[1] - w[0]) / period).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        // The rate of the turn's size is at most the angular speed (√3 · 2°/s for three axes).
        assert!(rate < 2.0 * 3f64.sqrt() * 1.05, "{rate} °/s");
    }
}
