//! A sweep's outcomes summed up: the success rate per margin (and per sex at the scene's
//! margin), the failures grouped by margin, step, failure kind and normalised reason, and the distributions of
//! the smallest clearance and of the procedure's duration over the successful runs.
//!
//! **Reasons** are grouped by [`normalise_reason`]: every number in the step's reason is
//! replaced by `#`. The reasons the steps give are whole sentences that carry measurements
//! (`motion 3 of 41 is not certified free: closer than the margin (swab_tip vs tongue) at
//! t = 0.412, clearance 1.87 mm (margin 2 mm)`), so two patients failing the same way differ
//! only in their numbers; what is left keeps the motion's label, the kind of failure and the
//! pair involved, which the part before the first `:` (often just the segment's label) would
//! lose. Digits inside names (`section2`, `depth_78`) are kept. Each group keeps the reason of
//! its first variant as an example.
//!
//! **Clearance**: each successful run's smallest clearance over the whole procedure (see
//! [`super::run::Success::min_clearance`]); the distribution over the successful runs at a
//! margin: min, 5th percentile, median, 95th percentile, max (nearest rank) and mean, with how
//! often each pair was the closest. The top-level one is at the scene's margin.
//!
//! **Placement** (sweeps with `--place`, at the scene's margin): per adjustment the travel used
//! by the placements found (|value| in mm or degrees: its [`Stats`]), how often each range
//! limit clamped the chosen candidate (over the placements found, and over every run: a failed
//! run counts its best candidate's), and the number of candidates tried.

use std::collections::BTreeMap;

use serde::Serialize;

use planner::geometry::Adjustment;

use super::patient::Sex;
use super::run::Outcome;

/// Summary statistics of a set of values (`None` when the set is empty).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// How many values.
    pub count: usize,
    pub min: Option<f64>,
    pub p5: Option<f64>,
    pub median: Option<f64>,
    pub p95: Option<f64>,
    pub max: Option<f64>,
    pub mean: Option<f64>,
}

impl Stats {
    /// Over `values` (in any order; the mean sums them in the order given).
    pub fn of(values: &[f64]) -> Self {
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let q = |p: f64| quantile(&sorted, p);
        Self {
            count: n,
            min: sorted.first().copied(),
            p5: q(0.05),
            median: q(0.5),
            p95: q(0.95),
            max: sorted.last().copied(),
            mean: (n > 0).then(|| values.iter().sum::<f64>() / n as f64),
        }
    }
}

/// The `p`-quantile of sorted values by the nearest-rank rule.
pub fn quantile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let rank = ((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    Some(sorted[rank - 1])
}

/// How often a pair was the closest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairCount {
    pub pair: [String; 2],
    pub count: usize,
}

/// The smallest-clearance distribution (mm), with the closest pairs (most frequent first).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Clearance {
    #[serde(flatten)]
    pub stats: Stats,
    pub closest: Vec<PairCount>,
}

/// The result at one margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginSummary {
    pub margin: f64,
    pub runs: usize,
    pub successes: usize,
    pub success_rate: f64,
    pub clearance: Clearance,
    /// Why the scene's file would not load with this margin (the loader's checks that the
    /// runs do not make: the holder's hole, the tube's bore), or `None`.
    pub loader_refusal: Option<String>,
}

/// The result for one sex at the scene's margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SexSummary {
    pub sex: Sex,
    pub runs: usize,
    pub successes: usize,
    pub success_rate: f64,
}

/// Runs that failed at the same margin, step and normalised reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailureGroup {
    pub margin: f64,
    /// The step's 1-based index in the task (0: the scene, the start, the procedure).
    pub index: usize,
    pub step: String,
    /// The failure's machine-readable kind (`unreachable`, `not_certified`...).
    pub kind: &'static str,
    /// See [`normalise_reason`].
    pub reason: String,
    pub count: usize,
    /// The first variant of the group and its reason as given.
    pub example_variant: usize,
    pub example: String,
    /// Every variant of the group, ascending.
    pub variants: Vec<usize>,
}

/// One adjustment's use over a placement sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AdjustmentUse {
    /// `x`, `y`, `height` (mm), `yaw`, `tilt` (degrees).
    pub adjustment: &'static str,
    pub unit: &'static str,
    /// |value| over the placements found.
    pub travel: Stats,
    /// How many placements found moved it at all (|value| > 1e-9).
    pub moved: usize,
    /// Chosen candidates clamped at the range's min / max, over the placements found.
    pub at_min: usize,
    pub at_max: usize,
    /// The same over every run (a run without a placement counts its best candidate).
    pub at_min_all: usize,
    pub at_max_all: usize,
}

/// The placement search over a sweep (see the module's documentation), at the scene's margin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlacementSummary {
    /// Runs that searched (those whose head could be built).
    pub runs: usize,
    /// Of those, with a placement found.
    pub placed: usize,
    /// Placements found at the file's layout (no travel at all).
    pub nominal: usize,
    /// Weighted travel (mm, 1° = 5 mm) of the placements found.
    pub weighted_travel_mm: Stats,
    pub adjustments: Vec<AdjustmentUse>,
    /// Candidates tried per run: over every run that searched, and over the placed ones.
    pub candidates_tried: Stats,
    pub candidates_tried_placed: Stats,
    /// Candidates refused by the riding-solid check, summed over every run.
    pub candidates_refused: usize,
    /// Runs without a placement by their best candidate's failure kind (`refused`: every
    /// candidate refused), most frequent first.
    pub unplaced_by_kind: Vec<KindCount>,
}

/// A failure kind and its count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KindCount {
    pub kind: &'static str,
    pub count: usize,
}

/// The placement summary of `outcomes` at `margin` (`None` when no run searched).
pub fn placement_summary(outcomes: &[&Outcome], margin: f64) -> Option<PlacementSummary> {
    let runs: Vec<&super::run::PlacementRun> =
        outcomes.iter().filter(|o| o.margin == margin).filter_map(|o| o.placement.as_ref()).collect();
    if runs.is_empty() {
        return None;
    }
    let placed: Vec<&&super::run::PlacementRun> = runs.iter().filter(|r| r.placement.is_some()).collect();
    let found: Vec<planner::scene::Placement> = placed.iter().filter_map(|r| r.placement).collect();
    let count = |rs: &mut dyn Iterator<Item = &&super::run::PlacementRun>, a: Adjustment, max: bool| {
        rs.filter(|r| r.limits.contains(&(a, max))).count()
    };
    let adjustments = Adjustment::ALL
        .into_iter()
        .map(|a| {
            let values: Vec<f64> = found.iter().map(|p| p.get_in_file_units(a).abs()).collect();
            AdjustmentUse {
                adjustment: a.name(),
                unit: a.file_unit(),
                moved: values.iter().filter(|v| **v > 1e-9).count(),
                travel: Stats::of(&values),
                at_min: count(&mut placed.iter().copied(), a, false),
                at_max: count(&mut placed.iter().copied(), a, true),
                at_min_all: count(&mut runs.iter(), a, false),
                at_max_all: count(&mut runs.iter(), a, true),
            }
        })
        .collect();
    let mut kinds: BTreeMap<&'static str, usize> = BTreeMap::new();
    for k in runs.iter().filter_map(|r| r.best_kind) {
        *kinds.entry(k).or_insert(0) += 1;
    }
    let mut unplaced_by_kind: Vec<KindCount> =
        kinds.into_iter().map(|(kind, count)| KindCount { kind, count }).collect();
    unplaced_by_kind.sort_by(|a, b| b.count.cmp(&a.count).then(a.kind.cmp(b.kind)));
    let tried = |rs: &[&super::run::PlacementRun]| Stats::of(&rs.iter().map(|r| r.tried as f64).collect::<Vec<_>>());
    let placed_runs: Vec<&super::run::PlacementRun> = placed.iter().map(|r| **r).collect();
    Some(PlacementSummary {
        runs: runs.len(),
        placed: found.len(),
        nominal: found.iter().filter(|p| p.weighted_travel() == 0.0).count(),
        weighted_travel_mm: Stats::of(&found.iter().map(|p| p.weighted_travel()).collect::<Vec<_>>()),
        adjustments,
        candidates_tried: tried(&runs),
        candidates_tried_placed: tried(&placed_runs),
        candidates_refused: runs.iter().map(|r| r.refused).sum(),
        unplaced_by_kind,
    })
}

/// The whole sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub variants: usize,
    pub men: usize,
    pub women: usize,
    pub seed: u64,
    /// The scene's margin, which `success_rate`, `by_sex`, `clearance` and `duration_s` are at.
    pub margin: f64,
    pub success_rate: f64,
    pub by_margin: Vec<MarginSummary>,
    pub by_sex: Vec<SexSummary>,
    /// Sorted by margin, then most frequent first, then step index and reason.
    pub failures: Vec<FailureGroup>,
    pub clearance: Clearance,
    /// The procedure's duration (s) over the successful runs.
    pub duration_s: Stats,
    /// The placement search's statistics (sweeps with `--place` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub placement: Option<PlacementSummary>,
}

fn rate(successes: usize, runs: usize) -> f64 {
    if runs == 0 {
        0.0
    } else {
        successes as f64 / runs as f64
    }
}

/// Sums up `outcomes` (in any order: they are taken in (variant, margin) order) of a sweep of
/// `variants` patients seeded with `seed` on a scene whose margin is `scene_margin`;
/// `refusals` are the loader's (see [`super::run::loader_refusals`]).
pub fn summarise(
    outcomes: &[Outcome],
    variants: usize,
    seed: u64,
    scene_margin: f64,
    refusals: &[(f64, String)],
) -> Summary {
    let mut sorted: Vec<&Outcome> = outcomes.iter().collect();
    sorted.sort_by(|a, b| a.variant.cmp(&b.variant).then(a.margin.total_cmp(&b.margin)));
    let mut margins: Vec<f64> = sorted.iter().map(|o| o.margin).collect();
    margins.sort_by(f64::total_cmp);
    margins.dedup();

    let at = |m: f64| sorted.iter().copied().filter(move |o| o.margin == m);
    let clearance = |m: f64| -> Clearance {
        let values: Vec<f64> = at(m).filter_map(|o| o.result.as_ref().ok().and_then(|s| s.min_clearance)).collect();
        let mut pairs: BTreeMap<[String; 2], usize> = BTreeMap::new();
        for p in at(m).filter_map(|o| o.result.as_ref().ok().and_then(|s| s.closest.as_ref())) {
            *pairs.entry(p.clone()).or_insert(0) += 1;
        }
        let mut closest: Vec<PairCount> = pairs.into_iter().map(|(pair, count)| PairCount { pair, count }).collect();
        closest.sort_by(|a, b| b.count.cmp(&a.count).then_with(|| a.pair.cmp(&b.pair)));
        Clearance { stats: Stats::of(&values), closest }
    };
    let by_margin: Vec<MarginSummary> = margins
        .iter()
        .map(|&m| {
            let runs = at(m).count();
            let successes = at(m).filter(|o| o.result.is_ok()).count();
            MarginSummary {
                margin: m,
                runs,
                successes,
                success_rate: rate(successes, runs),
                clearance: clearance(m),
                loader_refusal: refusals.iter().find(|(r, _)| *r == m).map(|(_, why)| why.clone()),
            }
        })
        .collect();
    let by_sex: Vec<SexSummary> = [Sex::Man, Sex::Woman]
        .into_iter()
        .map(|sex| {
            let runs = at(scene_margin).filter(|o| o.sex == sex).count();
            let successes = at(scene_margin).filter(|o| o.sex == sex && o.result.is_ok()).count();
            SexSummary { sex, runs, successes, success_rate: rate(successes, runs) }
        })
        .collect();

    let mut groups: BTreeMap<(u64, usize, String, &str, String), FailureGroup> = BTreeMap::new();
    for o in &sorted {
        let Err(f) = &o.result else { continue };
        let reason = normalise_reason(&f.reason);
        // Margins are ≥ 0, so their bits order as the numbers do.
        let key = (o.margin.to_bits(), f.index, f.step.clone(), f.kind, reason.clone());
        let group = groups.entry(key).or_insert_with(|| FailureGroup {
            margin: o.margin,
            index: f.index,
            step: f.step.clone(),
            kind: f.kind,
            reason,
            count: 0,
            example_variant: o.variant,
            example: f.reason.clone(),
            variants: Vec::new(),
        });
        group.count += 1;
        group.variants.push(o.variant);
    }
    let mut failures: Vec<FailureGroup> = groups.into_values().collect();
    failures.sort_by(|a, b| {
        a.margin
            .total_cmp(&b.margin)
            .then(b.count.cmp(&a.count))
            .then(a.index.cmp(&b.index))
            .then_with(|| a.step.cmp(&b.step))
            .then_with(|| a.kind.cmp(b.kind))
            .then_with(|| a.reason.cmp(&b.reason))
    });

    let durations: Vec<f64> = at(scene_margin).filter_map(|o| o.result.as_ref().ok().map(|s| s.duration_s)).collect();

    let men = (0..variants).filter(|&i| Sex::of_variant(i) == Sex::Man).count();
    Summary {
        variants,
        men,
        women: variants - men,
        seed,
        margin: scene_margin,
        success_rate: by_margin.iter().find(|m| m.margin == scene_margin).map_or(0.0, |m| m.success_rate),
        by_margin,
        by_sex,
        failures,
        clearance: clearance(scene_margin),
        duration_s: Stats::of(&durations),
        placement: placement_summary(&sorted, scene_margin),
    }
}

/// A failure reason with every number replaced by `#` (see the module's documentation): a
/// number starts at a digit, or at a sign or point right before a digit, that does not follow a
/// letter, digit or `_`, and runs over digits, one point and an exponent.
pub fn normalise_reason(reason: &str) -> String {
    let chars: Vec<char> = reason.chars().collect();
    let mut out = String::with_capacity(reason.len());
    let mut i = 0;
    let word = |c: char| c.is_alphanumeric() || c == '_';
    while i < chars.len() {
        let c = chars[i];
        let after_word = i > 0 && word(chars[i - 1]);
        let digit_at = |k: usize| chars.get(k).is_some_and(char::is_ascii_digit);
        let starts = !after_word
            && (c.is_ascii_digit()
                || ((c == '-' || c == '+' || c == '\u{2212}')
                    && (digit_at(i + 1) || (chars.get(i + 1) == Some(&'.') && digit_at(i + 2))))
                || (c == '.' && digit_at(i + 1)));
        if !starts {
            out.push(c);
            i += 1;
            continue;
        }
        if !c.is_ascii_digit() && c != '.' {
            i += 1; // the sign
        }
        let mut point = false;
        while i < chars.len() {
            match chars[i] {
                d if d.is_ascii_digit() => i += 1,
                '.' if !point && digit_at(i + 1) => {
                    point = true;
                    i += 1;
                }
                'e' | 'E' => {
                    let k = if matches!(chars.get(i + 1), Some('-' | '+')) { i + 2 } else { i + 1 };
                    if digit_at(k) {
                        i = k;
                        point = true; // no point after the exponent
                    } else {
                        break;
                    }
                }
                _ => break,
            }
        }
        out.push('#');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_become_hashes_and_names_keep_their_digits() {
        let r = "insert along the corridor: motion 3 of 41 is not certified free: closer than the margin \
                 (section2 vs tongue) at t = 0.412, clearance -1.87 mm (margin 2 mm)";
        assert_eq!(
            normalise_reason(r),
            "insert along the corridor: motion # of # is not certified free: closer than the margin \
             (section2 vs tongue) at t = #, clearance # mm (margin # mm)"
        );
        assert_eq!(normalise_reason("at (700.0, -0.5, 1.2e-3) mm, [window +2 mm]"), "at (#, #, #) mm, [window # mm]");
        assert_eq!(normalise_reason("depth_78.yaml angles [1.5, -.5]°"), "depth_78.yaml angles [#, #]°");
        assert_eq!(normalise_reason("no numbers: here."), "no numbers: here.");
        assert_eq!(normalise_reason("1. then 2"), "#. then #");
    }

    #[test]
    fn quantiles_by_nearest_rank() {
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        let s = Stats::of(&v);
        assert_eq!((s.min, s.p5, s.median, s.p95, s.max), (Some(1.0), Some(5.0), Some(50.0), Some(95.0), Some(100.0)));
        assert_eq!(s.mean, Some(50.5));
        let e = Stats::of(&[]);
        assert_eq!((e.count, e.min, e.mean), (0, None, None));
    }
}
