//! The one random generator of a planning run: ChaCha8 seeded from a `u64`.
//!
//! Floats are built from raw 64-bit words here rather than through `rand`'s distributions, so a
//! seed gives the same stream of samples regardless of how `rand`'s sampling code evolves: the
//! ChaCha8 word stream itself is fixed by its specification.

use rand::SeedableRng;
use rand_chacha::rand_core::Rng;
use rand_chacha::ChaCha8Rng;

use crate::space::PlanningSpace;

/// Seeded generator used for every random choice of a planner.
#[derive(Debug, Clone)]
pub struct PlannerRng {
    inner: ChaCha8Rng,
}

impl PlannerRng {
    /// A generator seeded from `seed`.
    pub fn new(seed: u64) -> Self {
        Self { inner: ChaCha8Rng::seed_from_u64(seed) }
    }

    /// Rebuilds a generator from a saved [`PlannerRng::state`].
    pub fn from_state(state: &RngState) -> Self {
        let mut inner = ChaCha8Rng::from_seed(state.seed);
        inner.set_stream(state.stream);
        inner.set_word_pos(state.word_pos);
        Self { inner }
    }

    /// The position in the stream, to save and resume a generator exactly.
    pub fn state(&self) -> RngState {
        RngState { seed: self.inner.get_seed(), stream: self.inner.get_stream(), word_pos: self.inner.get_word_pos() }
    }

    /// Uniform in `[0, 1)`, with 53 random bits.
    #[inline]
    pub fn unit(&mut self) -> f64 {
        (self.inner.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform index in `0..n` (`n > 0`; returns 0 for `n == 0`). Multiply-shift: the bias is
    /// below 2⁻³² for any realistic `n`, irrelevant for sampling.
    #[inline]
    pub fn below(&mut self, n: usize) -> usize {
        (((self.inner.next_u64() >> 32) * n as u64) >> 32) as usize
    }

    /// Fills `out` with a uniform sample of the space's box.
    #[inline]
    pub fn sample_into(&mut self, space: &PlanningSpace, out: &mut [f64]) {
        for ((o, lo), hi) in out.iter_mut().zip(&space.lower).zip(&space.upper) {
            *o = lo + (hi - lo) * self.unit();
        }
    }
}

/// A saved generator position (seed, stream and word position of the ChaCha8 stream).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RngState {
    /// The 32-byte ChaCha key.
    pub seed: [u8; 32],
    /// The stream number.
    pub stream: u64,
    /// Position in the stream, in 32-bit words.
    pub word_pos: u128,
}
