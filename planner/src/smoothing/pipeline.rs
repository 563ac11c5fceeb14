//! The smoothing pipeline: verify the input, shortcut, resample into knots, build certified
//! regions, solve the QP, re-check every segment with `motion_is_valid`, shrink the regions and
//! solve again when a check fails, and fall back to the shortcut path when nothing passes.

use rand_chacha::ChaCha8Rng;

use super::cost::acceleration_cost;
use super::qp::{KnotQp, QpError, QpSettings, QpStatus};
use super::regions::{build_regions, knot_bounds, SegmentRegion};
use super::resample::resample_path;
use super::shortcut::{dedup, shortcut, ShortcutOutcome, ShortcutSettings};
use super::{check_path, SmoothingError};
use crate::space::{Config, PlanningSpace, Validity};

/// Settings of [`smooth_path`] and [`smooth_knots`].
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothingSettings {
    pub shortcut: ShortcutSettings,
    /// About how many knots the path is resampled into before the QP (by metric length; every
    /// vertex is kept).
    pub knot_count: usize,
    /// How many times a segment whose knots no certified box contains is halved before it is
    /// pinned.
    pub max_refinements: usize,
    pub qp: QpSettings,
    /// How many times the regions may shrink after a failed re-check (or QP failure).
    pub max_shrinks: usize,
    /// Factor applied to the regions' slack at each shrink, in (0, 1).
    pub shrink_factor: f64,
    /// Verify every input segment with `motion_is_valid` first (the guarantee rests on it; turn
    /// off only for a path already proven segment by segment).
    pub verify_input: bool,
}

impl Default for SmoothingSettings {
    fn default() -> Self {
        Self {
            shortcut: ShortcutSettings::default(),
            knot_count: 40,
            max_refinements: 3,
            qp: QpSettings::default(),
            max_shrinks: 4,
            shrink_factor: 0.5,
            verify_input: true,
        }
    }
}

impl SmoothingSettings {
    fn validate(&self) -> Result<(), SmoothingError> {
        if self.knot_count < 2 {
            return Err(SmoothingError::BadSettings("knot_count must be ≥ 2".into()));
        }
        if !(self.shrink_factor > 0.0 && self.shrink_factor < 1.0) {
            return Err(SmoothingError::BadSettings("shrink_factor must be in (0, 1)".into()));
        }
        Ok(())
    }
}

/// Why the QP result was not used.
#[derive(Debug, Clone, PartialEq)]
pub enum FallbackReason {
    /// The last QP attempt failed (status, or bounds violated beyond tolerance).
    Qp(QpError),
    /// The last QP result had a segment (index into its knots) failing `motion_is_valid`.
    RecheckFailed { segment: usize },
}

/// What the QP stage produced.
#[derive(Debug, Clone, PartialEq)]
pub enum SmoothingOutcome {
    /// The QP result passed the re-check after `shrinks` shrinks (regions at `shrink` of their
    /// slack).
    Smoothed { shrinks: usize, shrink: f64, status: QpStatus },
    /// Every attempt failed: the input of the QP stage is returned unchanged.
    FellBack { attempts: usize, reason: FallbackReason },
    /// The input of the QP stage is one straight segment, returned unchanged without a solve.
    /// The QP's cost separates by coordinate and each coordinate's optimum is the same profile
    /// between its two end values, so its optimum lies on that segment: it would only re-space
    /// the knots along it (which the time scaling's arc length ignores) and hand the time
    /// scaling and the certification collinear "corners" at the solver's tolerance.
    Straight,
}

/// Result of [`smooth_knots`].
#[derive(Debug, Clone, PartialEq)]
pub struct KnotSmoothing {
    /// The smoothed path (or the input on fall-back); every segment proven.
    pub path: Vec<Config>,
    pub outcome: SmoothingOutcome,
    /// The resampled (and refined) knots the QP started from: the same geometric path as the
    /// input.
    pub initial_knots: Vec<Config>,
    /// [`acceleration_cost`] of `initial_knots` and of the QP's knots (equal on fall-back).
    pub cost_before: f64,
    pub cost_after: f64,
    /// Segments of knots no certified box covered (kept in place).
    pub pinned_segments: usize,
    /// Motion checks made by the re-checks.
    pub checks: usize,
}

/// Result of [`smooth_path`].
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothingReport {
    /// The final path: start and goal of the input, every segment proven.
    pub path: Vec<Config>,
    pub shortcut: ShortcutOutcome,
    pub smoothing: KnotSmoothing,
}

/// Shortcuts `path`, then smooths it with [`smooth_knots`]. Deterministic for a given generator
/// state. Errors only for bad input (including an input segment that fails the motion check when
/// `verify_input` is set) or settings; a failing QP falls back to the shortcut path.
pub fn smooth_path<V: Validity + ?Sized>(
    space: &PlanningSpace,
    path: &[Config],
    validity: &V,
    settings: &SmoothingSettings,
    rng: &mut ChaCha8Rng,
) -> Result<SmoothingReport, SmoothingError> {
    settings.validate()?;
    check_path(space, path)?;
    if settings.verify_input {
        verify_segments(path, validity)?;
    }
    let shortcut = shortcut(space, path, validity, &settings.shortcut, rng)?;
    let smoothing = smooth_knots_checked(space, &shortcut.path, validity, settings)?;
    Ok(SmoothingReport { path: smoothing.path.clone(), shortcut, smoothing })
}

/// The QP stage alone: resample `path` into knots, build certified regions, solve, re-check,
/// shrink (at most `max_shrinks` times), fall back to `path`. Verifies `path` first when
/// `verify_input` is set.
pub fn smooth_knots<V: Validity + ?Sized>(
    space: &PlanningSpace,
    path: &[Config],
    validity: &V,
    settings: &SmoothingSettings,
) -> Result<KnotSmoothing, SmoothingError> {
    settings.validate()?;
    check_path(space, path)?;
    if settings.verify_input {
        verify_segments(path, validity)?;
    }
    smooth_knots_checked(space, path, validity, settings)
}

fn verify_segments<V: Validity + ?Sized>(path: &[Config], validity: &V) -> Result<(), SmoothingError> {
    match path.windows(2).position(|w| !validity.motion_is_valid(&w[0], &w[1])) {
        Some(index) => Err(SmoothingError::InvalidSegment { index }),
        None => Ok(()),
    }
}

fn smooth_knots_checked<V: Validity + ?Sized>(
    space: &PlanningSpace,
    path: &[Config],
    validity: &V,
    settings: &SmoothingSettings,
) -> Result<KnotSmoothing, SmoothingError> {
    let straight = dedup(space, path.to_vec());
    if straight.len() <= 2 {
        let cost = acceleration_cost(space, &straight);
        return Ok(KnotSmoothing {
            path: straight.clone(),
            outcome: SmoothingOutcome::Straight,
            cost_before: cost,
            cost_after: cost,
            initial_knots: straight,
            pinned_segments: 0,
            checks: 0,
        });
    }
    let mut knots = resample_path(space, path, settings.knot_count);
    let regions = build_regions(space, validity, &mut knots, settings.max_refinements);
    let pinned_segments = regions.iter().filter(|r| matches!(r, SegmentRegion::Pinned)).count();
    let cost_before = acceleration_cost(space, &knots);
    let mut checks = 0;
    let mut shrink = 1.0;
    let mut reason = None;
    for attempt in 0..=settings.max_shrinks {
        let bounds = knot_bounds(space, &knots, &regions, shrink);
        // Assembly errors are input errors (they cannot improve with smaller regions).
        let qp = KnotQp::new(space, &knots, &bounds, &settings.qp)?;
        match qp.solve() {
            Ok(solution) => {
                // Certified by construction; proven again here with the exact check, because the
                // certificate is only as good as `free_radius`.
                let smoothed = dedup(space, solution.knots.clone());
                let mut failed = None;
                for (segment, w) in smoothed.windows(2).enumerate() {
                    checks += 1;
                    if !validity.motion_is_valid(&w[0], &w[1]) {
                        failed = Some(segment);
                        break;
                    }
                }
                match failed {
                    None => {
                        return Ok(KnotSmoothing {
                            path: smoothed,
                            outcome: SmoothingOutcome::Smoothed { shrinks: attempt, shrink, status: solution.status },
                            cost_after: acceleration_cost(space, &solution.knots),
                            initial_knots: knots,
                            cost_before,
                            pinned_segments,
                            checks,
                        });
                    }
                    Some(segment) => reason = Some(FallbackReason::RecheckFailed { segment }),
                }
            }
            Err(e) => reason = Some(FallbackReason::Qp(e)),
        }
        shrink *= settings.shrink_factor;
    }
    Ok(KnotSmoothing {
        path: path.to_vec(),
        outcome: SmoothingOutcome::FellBack {
            attempts: settings.max_shrinks + 1,
            // The loop runs at least once, so a reason is always set; a missing one would only
            // mean "no attempt", reported as a failed check of segment 0.
            reason: reason.unwrap_or(FallbackReason::RecheckFailed { segment: 0 }),
        },
        initial_knots: knots,
        cost_before,
        cost_after: cost_before,
        pinned_segments,
        checks,
    })
}
