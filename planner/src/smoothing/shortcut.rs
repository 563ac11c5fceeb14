//! Bounded shortcutting: replace a stretch of the path by the straight segment between two of its
//! points when `motion_is_valid` proves that segment. Every segment of the result is either a
//! piece of an input segment (valid because the input is) or a proven shortcut.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::resample::{cumulative_lengths, locate, path_length};
use super::{check_path, SmoothingError};
use crate::space::{Config, PlanningSpace, Validity};

/// How shortcut candidates are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShortcutStrategy {
    /// Two points drawn uniformly by arc length (anywhere on the path, not only vertices) from
    /// the caller's seeded generator: the classic random shortcut.
    Random,
    /// Deterministic greedy sweep over vertices: from each vertex, the farthest later vertex
    /// reachable by a valid straight segment.
    Sweep,
}

/// Settings of [`shortcut`].
#[derive(Debug, Clone, PartialEq)]
pub struct ShortcutSettings {
    /// Largest number of candidate pairs tried (each costs at most one motion check).
    pub max_attempts: usize,
    pub strategy: ShortcutStrategy,
    /// A candidate is checked only if it shortens the path by more than this (mm): a check that
    /// cannot gain anything is wasted.
    pub min_gain: f64,
}

impl Default for ShortcutSettings {
    fn default() -> Self {
        Self { max_attempts: 200, strategy: ShortcutStrategy::Random, min_gain: 1e-6 }
    }
}

/// What [`shortcut`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct ShortcutOutcome {
    /// The shortened path: same end points, every segment proven.
    pub path: Vec<Config>,
    /// Candidate pairs drawn.
    pub attempts: usize,
    /// Motion checks made (candidates that could shorten the path).
    pub checks: usize,
    /// Shortcuts accepted.
    pub accepted: usize,
    /// Metric length before and after (mm).
    pub length_before: f64,
    pub length_after: f64,
}

/// Shortens `path` by at most `settings.max_attempts` shortcut attempts. The input path must be
/// valid segment by segment (it is not re-checked here; [`super::smooth_path`] does that). The
/// result is deterministic for a given generator state; `rng` is not used by
/// [`ShortcutStrategy::Sweep`].
pub fn shortcut<V: Validity + ?Sized>(
    space: &PlanningSpace,
    path: &[Config],
    validity: &V,
    settings: &ShortcutSettings,
    rng: &mut ChaCha8Rng,
) -> Result<ShortcutOutcome, SmoothingError> {
    check_path(space, path)?;
    if !(settings.min_gain.is_finite() && settings.min_gain >= 0.0) {
        return Err(SmoothingError::BadSettings("shortcut min_gain must be finite and ≥ 0".into()));
    }
    let length_before = path_length(space, path);
    let mut path = dedup(space, path.to_vec());
    let mut outcome = ShortcutOutcome {
        path: Vec::new(),
        attempts: 0,
        checks: 0,
        accepted: 0,
        length_before,
        length_after: length_before,
    };
    match settings.strategy {
        ShortcutStrategy::Random => random(space, &mut path, validity, settings, rng, &mut outcome),
        ShortcutStrategy::Sweep => sweep(space, &mut path, validity, settings, &mut outcome),
    }
    outcome.length_after = path_length(space, &path);
    outcome.path = path;
    Ok(outcome)
}

fn random<V: Validity + ?Sized>(
    space: &PlanningSpace,
    path: &mut Vec<Config>,
    validity: &V,
    settings: &ShortcutSettings,
    rng: &mut ChaCha8Rng,
    outcome: &mut ShortcutOutcome,
) {
    while outcome.attempts < settings.max_attempts {
        if path.len() < 3 {
            // A single segment cannot be shortened.
            break;
        }
        outcome.attempts += 1;
        let cumulative = cumulative_lengths(space, path);
        let total = cumulative[cumulative.len() - 1];
        let (mut a, mut b) = (rng.random_range(0.0..1.0) * total, rng.random_range(0.0..1.0) * total);
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        let (ia, pa) = locate(space, path, &cumulative, a);
        let (ib, pb) = locate(space, path, &cumulative, b);
        if ia == ib {
            // Both on one straight segment: nothing to gain.
            continue;
        }
        // Path length between the two points is b − a.
        if (b - a) - space.distance(&pa, &pb) <= settings.min_gain {
            continue;
        }
        outcome.checks += 1;
        if validity.motion_is_valid(&pa, &pb) {
            // path[..=ia], pa, pb, path[ib+1..]: pa lies on segment ia and pb on segment ib, so
            // the kept pieces are sub-segments of proven segments.
            let mut next = Vec::with_capacity(path.len());
            next.extend_from_slice(&path[..=ia]);
            next.push(pa);
            next.push(pb);
            next.extend_from_slice(&path[ib + 1..]);
            *path = dedup(space, next);
            outcome.accepted += 1;
        }
    }
}

fn sweep<V: Validity + ?Sized>(
    space: &PlanningSpace,
    path: &mut Vec<Config>,
    validity: &V,
    settings: &ShortcutSettings,
    outcome: &mut ShortcutOutcome,
) {
    let mut i = 0;
    'outer: while i + 2 < path.len() {
        // Farthest first, so that one accepted check removes as much as possible.
        for j in (i + 2..path.len()).rev() {
            if outcome.attempts >= settings.max_attempts {
                break 'outer;
            }
            outcome.attempts += 1;
            let along: f64 = path[i..=j].windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
            if along - space.distance(&path[i], &path[j]) <= settings.min_gain {
                continue;
            }
            outcome.checks += 1;
            if validity.motion_is_valid(&path[i], &path[j]) {
                path.drain(i + 1..j);
                outcome.accepted += 1;
                break;
            }
        }
        i += 1;
    }
}

/// Drops consecutive duplicates (zero metric distance), keeping the last point.
pub(crate) fn dedup(space: &PlanningSpace, path: Vec<Config>) -> Vec<Config> {
    let n = path.len();
    let mut out: Vec<Config> = Vec::with_capacity(n);
    for (k, q) in path.into_iter().enumerate() {
        match out.last_mut() {
            Some(last) if space.distance(last, &q) <= 0.0 => {
                if k + 1 == n {
                    *last = q;
                }
            }
            _ => out.push(q),
        }
    }
    out
}
