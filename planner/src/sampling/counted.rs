//! A [`Validity`] wrapper that counts the checks a planner makes, for the statistics.

use crate::space::Validity;

/// Counts state and segment checks on the way to the wrapped world.
pub(crate) struct Counted<'a, V: Validity + ?Sized> {
    inner: &'a V,
    /// `is_valid` and `free_radius` calls.
    pub(crate) states: usize,
    /// `motion_is_valid` calls.
    pub(crate) motions: usize,
}

impl<'a, V: Validity + ?Sized> Counted<'a, V> {
    pub(crate) fn new(inner: &'a V) -> Self {
        Self { inner, states: 0, motions: 0 }
    }

    #[inline]
    pub(crate) fn is_valid(&mut self, q: &[f64]) -> bool {
        self.states += 1;
        self.inner.is_valid(q)
    }

    /// Free radius of a state already known to be valid; clamped at 0 so a world reporting a
    /// negative or NaN value cannot make a step shrink below the base step or a cost term blow up.
    #[inline]
    pub(crate) fn free_radius(&mut self, q: &[f64]) -> f64 {
        self.states += 1;
        let r = self.inner.free_radius(q);
        if r.is_nan() {
            0.0
        } else {
            r.max(0.0)
        }
    }

    #[inline]
    pub(crate) fn motion_is_valid(&mut self, a: &[f64], b: &[f64]) -> bool {
        self.motions += 1;
        self.inner.motion_is_valid(a, b)
    }
}
