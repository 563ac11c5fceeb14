//! The patient population of a sweep: who sits in the chair, drawn reproducibly.
//!
//! Each variant is one patient: a sex, a head size (length and breadth), a mouth opening, an
//! oral depth and a head pose. Variant `i` is a man for even `i` and a woman for odd `i`, so
//! every sweep is half men, half women exactly (one more man when the count is odd), and a
//! sweep of N variants is the first N patients of any longer sweep with the same seed.
//!
//! Anatomy (shared/reference/domain.md, "Numbers"), each a normal distribution **clipped** to
//! ±[`CLIP_SD`] standard deviations (a draw beyond is set to the bound, not redrawn):
//!
//! | quantity | men | women | source |
//! |---|---|---|---|
//! | head length | 195 ± 7.60 mm | 180 ± 7.60 mm | British 5/50/95 %iles 180/195/205 and 165/180/190 mm |
//! | head breadth | 155 ± 6.08 mm | 145 ± 4.56 mm | British 5/50/95 %iles 145/155/165 and 135/145/150 mm |
//! | mouth opening | 51.3 ± 8.3 mm | 44.3 ± 6.7 mm | max mouth opening, India (PMC3428458) |
//! | oral depth | 91.2 ± 4.4 mm | 84.5 ± 3.4 mm | incisors to posterior pharyngeal wall, Saudi adult swab study |
//!
//! - Head size: the tables give percentiles, so the mean is the 50th percentile and the standard
//!   deviation is (95th − 5th) / (2 × 1.6449), the 5-95 % span of a normal distribution.
//! - Mouth opening: of domain.md's two rows, the Indian one (PMC3428458). It covers all adults
//!   (the Chinese row is 18-26-year-olds only), its spread is the wider, so the sweep meets the
//!   small mouths the procedure has to cope with, and its observed ranges (39-70 / 36-56 mm) are
//!   those of the shipped `mouth_36` / `mouth_70` scene variants. It is a *maximum* opening: the
//!   patient is asked to open wide ("ah") for the swab, so it is used as the opening itself.
//! - Oral depth: the row domain.md says to use (the same as the `depth_78` / `depth_100`
//!   variants: women's mean − 2 SD, men's mean + 2 SD).
//!
//! Head pose, uniform, each a change from the scene's head pose: pitch by up to
//! ±[`PITCH_RANGE_DEG`], yaw by up to ±[`YAW_RANGE_DEG`] (added to the head's `pitch_deg` and
//! `yaw_deg`), and the position by up to ±[`POSITION_RANGE`] mm along each world axis. The
//! scene's head pose is the one its robot was set up for (the clinic's head is tilted back 10°,
//! as the procedure asks, and `pitch_down_15` re-aims the base for its head), so the patients
//! scatter around it: on the clinic, pitch from −5° to 25°.
//!
//! The [`Spread`] sets those three half-ranges: [`Spread::Clinic`] (the default: ±15°, ±20°,
//! ±10 mm, the patients of every earlier sweep, bit for bit) or [`Spread::Wide`] (±20° of
//! pitch, ±30° of yaw, ±50 mm per axis: on the clinic's 10° head, `pitch_deg` from −10° to
//! 30°; on a scene whose head has another `pitch_deg` p, from p − 20° to p + 20°). The draws
//! are the same words scaled by the half-range, so patient `i` of a wide sweep has patient
//! `i`'s anatomy and its pose changes scaled up.
//!
//! Randomness: one ChaCha8 stream per variant, seeded from the sweep's seed with the variant's
//! index as the stream number, floats built from the raw 64-bit words (as
//! `planner::sampling::rng` does), so a patient depends on (seed, index) only: not on the
//! number of variants, the thread that draws it, or `rand`'s sampling code.

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Normal draws are clipped to the mean ± this many standard deviations.
pub const CLIP_SD: f64 = 2.0;
/// The head's pitch changes by up to ± this, uniformly (degrees; positive tilts it back).
pub const PITCH_RANGE_DEG: f64 = 15.0;
/// The head's yaw changes by up to ± this, uniformly (degrees; positive turns the face to the
/// patient's left).
pub const YAW_RANGE_DEG: f64 = 20.0;
/// The head's position moves by up to ± this along each world axis (mm).
pub const POSITION_RANGE: f64 = 10.0;

/// The head-pose population: how far the patients' heads scatter around the scene's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Spread {
    /// ±[`PITCH_RANGE_DEG`], ±[`YAW_RANGE_DEG`], ±[`POSITION_RANGE`] mm.
    #[default]
    Clinic,
    /// ±[`WIDE_PITCH_RANGE_DEG`], ±[`WIDE_YAW_RANGE_DEG`], ±[`WIDE_POSITION_RANGE`] mm.
    Wide,
}

/// The wide spread's pitch change (degrees): the clinic's 10° head from −10° to 30°.
pub const WIDE_PITCH_RANGE_DEG: f64 = 20.0;
/// The wide spread's yaw change (degrees).
pub const WIDE_YAW_RANGE_DEG: f64 = 30.0;
/// The wide spread's position change per world axis (mm).
pub const WIDE_POSITION_RANGE: f64 = 50.0;

impl Spread {
    /// (pitch ± deg, yaw ± deg, position ± mm per axis).
    pub fn half_ranges(self) -> (f64, f64, f64) {
        match self {
            Spread::Clinic => (PITCH_RANGE_DEG, YAW_RANGE_DEG, POSITION_RANGE),
            Spread::Wide => (WIDE_PITCH_RANGE_DEG, WIDE_YAW_RANGE_DEG, WIDE_POSITION_RANGE),
        }
    }

    /// `clinic` or `wide`.
    pub fn name(self) -> &'static str {
        match self {
            Spread::Clinic => "clinic",
            Spread::Wide => "wide",
        }
    }
}

/// The standard normal's 95th percentile.
const Z95: f64 = 1.644_853_626_951_472_2;

/// A normal distribution (mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Normal {
    pub mean: f64,
    pub sd: f64,
}

impl Normal {
    /// From the 5th, 50th and 95th percentiles: mean the 50th, SD the 5-95 % span / (2 z95).
    pub const fn from_percentiles(p5: f64, p50: f64, p95: f64) -> Self {
        Self { mean: p50, sd: (p95 - p5) / (2.0 * Z95) }
    }

    /// The value `z` standard deviations from the mean, `z` clipped to ±[`CLIP_SD`].
    pub fn clipped(&self, z: f64) -> f64 {
        self.mean + self.sd * z.clamp(-CLIP_SD, CLIP_SD)
    }

    /// The clipped range `[mean − 2 SD, mean + 2 SD]`.
    pub fn bounds(&self) -> [f64; 2] {
        [self.clipped(-CLIP_SD), self.clipped(CLIP_SD)]
    }
}

/// The anatomy of one sex.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Anatomy {
    pub head_length: Normal,
    pub head_breadth: Normal,
    pub mouth_opening: Normal,
    pub oral_depth: Normal,
}

/// Men (see the module's table for the sources).
pub const MEN: Anatomy = Anatomy {
    head_length: Normal::from_percentiles(180.0, 195.0, 205.0),
    head_breadth: Normal::from_percentiles(145.0, 155.0, 165.0),
    mouth_opening: Normal { mean: 51.3, sd: 8.3 },
    oral_depth: Normal { mean: 91.2, sd: 4.4 },
};

/// Women (see the module's table for the sources).
pub const WOMEN: Anatomy = Anatomy {
    head_length: Normal::from_percentiles(165.0, 180.0, 190.0),
    head_breadth: Normal::from_percentiles(135.0, 145.0, 150.0),
    mouth_opening: Normal { mean: 44.3, sd: 6.7 },
    oral_depth: Normal { mean: 84.5, sd: 3.4 },
};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sex {
    Man,
    Woman,
}

impl Sex {
    /// Men at even indices, women at odd ones.
    pub fn of_variant(index: usize) -> Self {
        if index % 2 == 0 {
            Sex::Man
        } else {
            Sex::Woman
        }
    }

    pub fn anatomy(self) -> &'static Anatomy {
        match self {
            Sex::Man => &MEN,
            Sex::Woman => &WOMEN,
        }
    }
}

/// One sampled patient (mm, degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Patient {
    /// The variant's index, from 0.
    pub index: usize,
    pub sex: Sex,
    /// Glabella to the back of the head.
    pub head_length: f64,
    pub head_breadth: f64,
    /// Between the incisal edges (the head's `mouth.height`).
    pub mouth_opening: f64,
    /// Incisors to the posterior pharyngeal wall (the head's `oral_depth`).
    pub oral_depth: f64,
    /// Added to the head's `pitch_deg` (positive: further back, chin up).
    pub delta_pitch_deg: f64,
    /// Added to the head's `yaw_deg` (positive: the face further to the patient's left).
    pub delta_yaw_deg: f64,
    /// Added to the head's position, world frame.
    pub offset: [f64; 3],
}

/// A variant's generator: ChaCha8 seeded from `seed`, on stream `index`.
fn variant_rng(seed: u64, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index as u64);
    rng
}

/// Uniform in `[0, 1)` from 53 bits of one word.
fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Uniform in `[-half, half)`.
fn symmetric(rng: &mut ChaCha8Rng, half: f64) -> f64 {
    half * (2.0 * unit(rng) - 1.0)
}

/// A standard normal draw (Box-Muller, the cosine branch: two words per draw).
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1 = 1.0 - unit(rng); // (0, 1]: the logarithm stays finite
    let u2 = unit(rng);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

impl Patient {
    /// Patient `index` of the sweep seeded with `seed`, the clinic's spread.
    pub fn sample(seed: u64, index: usize) -> Self {
        Self::sample_in(seed, index, Spread::Clinic)
    }

    /// Patient `index` of the sweep seeded with `seed` at `spread`.
    pub fn sample_in(seed: u64, index: usize, spread: Spread) -> Self {
        let (pitch, yaw, position) = spread.half_ranges();
        let sex = Sex::of_variant(index);
        let a = sex.anatomy();
        let mut rng = variant_rng(seed, index);
        // The draw order is part of the format: changing it changes every sweep.
        let head_length = a.head_length.clipped(standard_normal(&mut rng));
        let head_breadth = a.head_breadth.clipped(standard_normal(&mut rng));
        let mouth_opening = a.mouth_opening.clipped(standard_normal(&mut rng));
        let oral_depth = a.oral_depth.clipped(standard_normal(&mut rng));
        let delta_pitch_deg = symmetric(&mut rng, pitch);
        let delta_yaw_deg = symmetric(&mut rng, yaw);
        let offset = [symmetric(&mut rng, position), symmetric(&mut rng, position), symmetric(&mut rng, position)];
        Self {
            index,
            sex,
            head_length,
            head_breadth,
            mouth_opening,
            oral_depth,
            delta_pitch_deg,
            delta_yaw_deg,
            offset,
        }
    }
}

/// The first `n` patients of the sweep seeded with `seed`, the clinic's spread.
pub fn patients(seed: u64, n: usize) -> Vec<Patient> {
    patients_in(seed, n, Spread::Clinic)
}

/// The first `n` patients of the sweep seeded with `seed` at `spread`.
pub fn patients_in(seed: u64, n: usize, spread: Spread) -> Vec<Patient> {
    (0..n).map(|i| Patient::sample_in(seed, i, spread)).collect()
}
