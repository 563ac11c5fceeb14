//! Node coordinates in one flat buffer, with nearest-neighbour queries by linear scan.
//!
//! A linear scan over a contiguous buffer is a few microseconds for thousands of nodes in 4–5
//! dimensions, and it is trivially deterministic: ties go to the lowest index.

/// Coordinates of `len` points of dimension `dim`, stored contiguously.
#[derive(Debug, Clone, PartialEq)]
pub struct PointSet {
    dim: usize,
    coords: Vec<f64>,
}

/// The parent of a tree's root (see [`PointSet::path_to_root`]).
pub(crate) const NO_PARENT: u32 = u32::MAX;

impl PointSet {
    /// The points from `i` up to its tree's root, following `parent` (one entry per point,
    /// [`NO_PARENT`] at the root).
    pub(crate) fn path_to_root(&self, parent: &[u32], mut i: usize) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        loop {
            out.push(self.get(i).to_vec());
            match parent[i] {
                NO_PARENT => return out,
                p => i = p as usize,
            }
        }
    }

    /// An empty set with room for `capacity` points.
    pub fn with_capacity(dim: usize, capacity: usize) -> Self {
        Self { dim, coords: Vec::with_capacity(dim * capacity) }
    }

    /// Number of points.
    #[inline]
    pub fn len(&self) -> usize {
        self.coords.len().checked_div(self.dim).unwrap_or(0)
    }

    /// Appends a point (of the set's dimension) and returns its index.
    #[inline]
    pub fn push(&mut self, q: &[f64]) -> usize {
        debug_assert_eq!(q.len(), self.dim);
        let i = self.len();
        self.coords.extend_from_slice(q);
        i
    }

    /// Point `i`.
    #[inline]
    pub fn get(&self, i: usize) -> &[f64] {
        &self.coords[i * self.dim..(i + 1) * self.dim]
    }

    /// Index and distance of the point nearest to `q` in the weighted L1 metric, ties to the
    /// lowest index; `None` when empty.
    #[inline]
    pub fn nearest(&self, weights: &[f64], q: &[f64]) -> Option<(usize, f64)> {
        let mut best = (usize::MAX, f64::INFINITY);
        for (i, p) in self.coords.chunks_exact(self.dim).enumerate() {
            // Partial sums only grow, so a point can be abandoned as soon as it is no closer.
            let mut d = 0.0;
            for ((a, b), w) in p.iter().zip(q).zip(weights) {
                d += w * (a - b).abs();
                if d >= best.1 {
                    break;
                }
            }
            if d < best.1 {
                best = (i, d);
            }
        }
        (best.0 != usize::MAX).then_some(best)
    }

    /// The `k` points nearest to `q` (ascending distance, ties by index), into `out` (cleared first).
    pub fn k_nearest(&self, weights: &[f64], q: &[f64], k: usize, out: &mut Vec<(usize, f64)>) {
        out.clear();
        if k == 0 {
            return;
        }
        for (i, p) in self.coords.chunks_exact(self.dim).enumerate() {
            let bound = if out.len() == k { out[k - 1].1 } else { f64::INFINITY };
            let mut d = 0.0;
            for ((a, b), w) in p.iter().zip(q).zip(weights) {
                d += w * (a - b).abs();
                if d >= bound {
                    break;
                }
            }
            if d < bound {
                // Insertion into a short sorted list; equal distances keep the earlier index first.
                let pos = out.partition_point(|&(_, e)| e <= d);
                if out.len() == k {
                    out.pop();
                }
                out.insert(pos, (i, d));
            }
        }
    }
}
