//! Sharded sweeps (`sweep --shard K/N`, `swabplan sweep-merge`): a sweep split over N
//! processes or machines and put back together.
//!
//! - [`Shard`]: `K/N`, 1-based; shard K takes the variants `i` with `i mod N == K − 1` of the
//!   patients the single run draws (patients depend on (seed, index, spread) only, see
//!   [`super::patient`]), so the N shards together are the single run.
//! - The shard's output, one JSON object per line: a [`ShardHeader`] (everything a merge must
//!   check: the scene's path and SHA-256, the program's version, seed, variants, margins,
//!   spread, placement, the loader's refusals, K and N) then one [`PatientLine`] per patient,
//!   ascending, with its runs at every margin.
//! - [`merge`]: the shards' lines checked (they agree, each shard once, each patient once and
//!   complete) and turned back into the single run's [`Outcome`]s, which
//!   [`super::summarise`] sums up as it does the single run's.
//!
//! Floats are written by `serde_json` (shortest round-trip form) and read back with its
//! `float_roundtrip` parser, so every number comes back bit for bit; the wall times are not
//! written (they depend on the load), so a shard's lines are deterministic too.

use std::fmt;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use planner::geometry::Adjustment;
use planner::scene::Placement;

use super::patient::{Sex, Spread};
use super::run::{Failure, Outcome, PlacementRun, Success};
use crate::steps::FailureKind;

/// `K/N`: shard K (1-based) of N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, 1 ≤ K ≤ N.
    pub index: usize,
    /// N, at least 1.
    pub count: usize,
}

/// A `--shard` value that is not `K/N` with 1 ≤ K ≤ N.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ShardError {
    #[error("`{0}`: expected K/N, such as 2/8")]
    Form(String),
    #[error("`{0}`: expected K and N whole numbers, such as 2/8")]
    NotANumber(String),
    #[error("`{0}`: expected 1 ≤ K ≤ N (K counts from 1)")]
    OutOfRange(String),
}

impl Shard {
    /// Parses `K/N`.
    pub fn parse(text: &str) -> Result<Self, ShardError> {
        let t = text.trim();
        let (k, n) = t.split_once('/').ok_or_else(|| ShardError::Form(t.to_string()))?;
        let num = |s: &str| s.trim().parse::<usize>().map_err(|_| ShardError::NotANumber(t.to_string()));
        let (index, count) = (num(k)?, num(n)?);
        if index == 0 || index > count {
            return Err(ShardError::OutOfRange(t.to_string()));
        }
        Ok(Self { index, count })
    }

    /// Whether variant `i` (from 0) is this shard's.
    pub fn takes(&self, variant: usize) -> bool {
        variant % self.count == self.index - 1
    }

    /// This shard's variants of a sweep of `variants` patients, ascending.
    pub fn variants(&self, variants: usize) -> Vec<usize> {
        (self.index - 1..variants).step_by(self.count).collect()
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The tag of a header line: `"record": "header"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeaderTag {
    Header,
}

/// The tag of a patient line: `"record": "patient"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PatientTag {
    Patient,
}

/// A margin at which the scene's file would not load, and why (see
/// [`super::run::loader_refusals`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoaderRefusal {
    pub margin: f64,
    pub reason: String,
}

/// A shard's first line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardHeader {
    pub schema_version: u32,
    pub record: HeaderTag,
    /// The scene file as given on the command line (the single run's JSON prints it).
    pub scene: String,
    /// SHA-256 of the scene file's bytes, lowercase hex.
    pub scene_sha256: String,
    /// The program's version.
    pub version: String,
    pub seed: u64,
    /// The whole sweep's number of patients.
    pub variants: usize,
    /// Every margin run (mm): those asked for and the scene's, ascending ([`super::margins`]).
    pub margins: Vec<f64>,
    /// The scene's own margin (mm).
    pub scene_margin: f64,
    pub spread: Spread,
    pub place: bool,
    pub loader_refusals: Vec<LoaderRefusal>,
    /// K (1-based).
    pub shard: usize,
    /// N.
    pub shards: usize,
    /// The number of patient lines that follow.
    pub patients: usize,
}

impl ShardHeader {
    /// The fields every shard of one sweep must share: (name, value as written).
    fn shared(&self) -> Vec<(&'static str, String)> {
        vec![
            ("schema_version", self.schema_version.to_string()),
            ("scene", j(&self.scene)),
            ("scene_sha256", j(&self.scene_sha256)),
            ("version", j(&self.version)),
            ("seed", self.seed.to_string()),
            ("variants", self.variants.to_string()),
            ("margins", j(&self.margins)),
            ("scene_margin", j(&self.scene_margin)),
            ("spread", j(&self.spread)),
            ("place", self.place.to_string()),
            ("loader_refusals", j(&self.loader_refusals)),
            ("shards", self.shards.to_string()),
        ]
    }
}

/// A value as JSON, for a message.
fn j<T: Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_else(|e| format!("<{e}>"))
}

/// A placement's values, internal units (mm, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacementValues {
    pub x: f64,
    pub y: f64,
    pub height: f64,
    pub yaw: f64,
    pub tilt: f64,
}

impl From<Placement> for PlacementValues {
    fn from(p: Placement) -> Self {
        let Placement { x, y, height, yaw, tilt } = p;
        Self { x, y, height, yaw, tilt }
    }
}

impl From<PlacementValues> for Placement {
    fn from(v: PlacementValues) -> Self {
        let PlacementValues { x, y, height, yaw, tilt } = v;
        Self { x, y, height, yaw, tilt }
    }
}

/// A range limit that clamped the chosen candidate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitRecord {
    /// `x`, `y`, `height`, `yaw`, `tilt`.
    pub adjustment: String,
    pub at_max: bool,
}

/// [`PlacementRun`] as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacementRecord {
    pub placement: Option<PlacementValues>,
    pub limits: Vec<LimitRecord>,
    pub tried: usize,
    pub refused: usize,
    pub best_kind: Option<String>,
}

/// [`Success`] as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuccessRecord {
    pub min_clearance: Option<f64>,
    pub closest: Option<[String; 2]>,
    pub duration_s: f64,
}

/// [`Failure`] as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailureRecord {
    pub index: usize,
    pub step: String,
    pub kind: String,
    pub reason: String,
}

/// A run's result: `{"ok": {...}}` or `{"failed": {...}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ResultRecord {
    Ok(SuccessRecord),
    Failed(FailureRecord),
}

/// One run of a patient at one margin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunRecord {
    pub margin: f64,
    pub result: ResultRecord,
    /// With `--place`, the search's record (`None` when the run failed before it).
    pub placement: Option<PlacementRecord>,
}

/// One patient's line: its runs at every margin, ascending.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PatientLine {
    pub schema_version: u32,
    pub record: PatientTag,
    /// The variant's index, from 0.
    pub variant: usize,
    pub sex: Sex,
    pub runs: Vec<RunRecord>,
}

impl RunRecord {
    /// The record of `o`.
    pub fn of(o: &Outcome) -> Self {
        let result = match &o.result {
            Ok(s) => ResultRecord::Ok(SuccessRecord {
                min_clearance: s.min_clearance,
                closest: s.closest.clone(),
                duration_s: s.duration_s,
            }),
            Err(f) => ResultRecord::Failed(FailureRecord {
                index: f.index,
                step: f.step.clone(),
                kind: f.kind.to_string(),
                reason: f.reason.clone(),
            }),
        };
        let placement = o.placement.as_ref().map(|p| PlacementRecord {
            placement: p.placement.map(PlacementValues::from),
            limits: p
                .limits
                .iter()
                .map(|(a, at_max)| LimitRecord { adjustment: a.name().into(), at_max: *at_max })
                .collect(),
            tried: p.tried,
            refused: p.refused,
            best_kind: p.best_kind.map(str::to_string),
        });
        Self { margin: o.margin, result, placement }
    }

    /// Back to the outcome of `variant` (its wall time unknown: 0), or what is wrong with it.
    fn outcome(&self, variant: usize, sex: Sex) -> Result<Outcome, String> {
        let result = match &self.result {
            ResultRecord::Ok(s) => {
                Ok(Success { min_clearance: s.min_clearance, closest: s.closest.clone(), duration_s: s.duration_s })
            }
            ResultRecord::Failed(f) => Err(Failure {
                index: f.index,
                step: f.step.clone(),
                kind: FailureKind::parse(&f.kind)
                    .map(FailureKind::name)
                    .ok_or_else(|| format!("runs: failure kind `{}` is not one of the sweep's", f.kind))?,
                reason: f.reason.clone(),
            }),
        };
        let placement = match &self.placement {
            None => None,
            Some(p) => Some(PlacementRun {
                placement: p.placement.map(Placement::from),
                limits: p
                    .limits
                    .iter()
                    .map(|l| {
                        Adjustment::ALL
                            .into_iter()
                            .find(|a| a.name() == l.adjustment)
                            .map(|a| (a, l.at_max))
                            .ok_or_else(|| {
                                format!("runs: adjustment `{}` is not x, y, height, yaw or tilt", l.adjustment)
                            })
                    })
                    .collect::<Result<_, _>>()?,
                tried: p.tried,
                refused: p.refused,
                best_kind: match p.best_kind.as_deref() {
                    None => None,
                    Some(BEST_REFUSED) => Some(BEST_REFUSED),
                    Some(k) => Some(
                        FailureKind::parse(k)
                            .map(FailureKind::name)
                            .ok_or_else(|| format!("runs: best candidate's kind `{k}` is not one of the sweep's"))?,
                    ),
                },
            }),
        };
        Ok(Outcome { variant, sex, margin: self.margin, result, placement, elapsed_s: 0.0 })
    }
}

/// A placement search's best kind when every candidate was refused.
const BEST_REFUSED: &str = "refused";

/// The patient lines of `outcomes` (in (variant, margin) order, as [`super::run_sweep`] returns
/// them): one per variant, its runs in order.
pub fn patient_lines(schema_version: u32, outcomes: &[Outcome]) -> Vec<PatientLine> {
    let mut lines: Vec<PatientLine> = Vec::new();
    for o in outcomes {
        match lines.last_mut() {
            Some(l) if l.variant == o.variant => l.runs.push(RunRecord::of(o)),
            _ => lines.push(PatientLine {
                schema_version,
                record: PatientTag::Patient,
                variant: o.variant,
                sex: o.sex,
                runs: vec![RunRecord::of(o)],
            }),
        }
    }
    lines
}

/// Why shards do not merge. Every message names the file (and line) at fault.
#[derive(Debug, Error)]
pub enum MergeError {
    #[error("no shard files given")]
    NoFiles,
    #[error("{file}: empty: expected a shard's header line (`swabplan sweep --shard K/N` writes one)")]
    Empty { file: String },
    #[error("{file}:{line}:{column}: {message}")]
    Line { file: String, line: usize, column: usize, message: String },
    #[error("{file}:{line}: {message}")]
    Patient { file: String, line: usize, message: String },
    #[error("{file}: `{field}` is {theirs}, but {first}'s is {ours}: the shards are not of one sweep")]
    Disagree { file: String, first: String, field: &'static str, theirs: String, ours: String },
    #[error("{file} and {other} are both shard {shard}")]
    Duplicate { file: String, other: String, shard: Shard },
    #[error("shard {shard} is missing (given: {given})")]
    Missing { shard: Shard, given: String },
}

/// One shard file read: its header and patients.
#[derive(Debug, Clone, PartialEq)]
pub struct ShardFile {
    /// The file's name, for messages.
    pub name: String,
    pub header: ShardHeader,
    /// Each patient line and its 1-based line number.
    pub patients: Vec<(usize, PatientLine)>,
}

fn line_error(file: &str, line: usize, e: &serde_json::Error) -> MergeError {
    // serde_json's message ends with " at line L column C" of the line given it.
    let text = e.to_string();
    let message = text.rsplit_once(" at line ").map_or(text.as_str(), |(m, _)| m).to_string();
    MergeError::Line { file: file.to_string(), line, column: e.column(), message }
}

/// Reads a shard file's `text` (`name` for messages): a header line, then exactly the
/// header's number of patient lines.
pub fn parse_shard(name: &str, text: &str, schema_version: u32) -> Result<ShardFile, MergeError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let Some((_, first)) = lines.next() else { return Err(MergeError::Empty { file: name.to_string() }) };
    let header: ShardHeader = serde_json::from_str(first).map_err(|e| line_error(name, 1, &e))?;
    if header.schema_version != schema_version {
        return Err(MergeError::Line {
            file: name.to_string(),
            line: 1,
            column: 1,
            message: format!("schema_version: expected {schema_version}, found {}", header.schema_version),
        });
    }
    let mut patients = Vec::new();
    for (n, l) in lines {
        let p: PatientLine = serde_json::from_str(l).map_err(|e| line_error(name, n, &e))?;
        if p.schema_version != schema_version {
            return Err(MergeError::Line {
                file: name.to_string(),
                line: n,
                column: 1,
                message: format!("schema_version: expected {schema_version}, found {}", p.schema_version),
            });
        }
        patients.push((n, p));
    }
    Ok(ShardFile { name: name.to_string(), header, patients })
}

/// The shards put back together.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The first file's header (every shard's agrees with it but for `shard` and `patients`).
    pub header: ShardHeader,
    /// Every run of the sweep, in (variant, margin) order.
    pub outcomes: Vec<Outcome>,
    /// The loader's refusals as [`super::summarise`] takes them.
    pub refusals: Vec<(f64, String)>,
}

/// Checks the shards (in any order) and returns the single run's outcomes: every header agrees
/// with the first's (scene, its hash, version, seed, variants, margins, spread, placement,
/// refusals, N), each shard 1..=N once, and each shard holds exactly its patients, ascending,
/// each with a run at every margin.
pub fn merge(files: &[ShardFile]) -> Result<Merged, MergeError> {
    let first = files.first().ok_or(MergeError::NoFiles)?;
    let ours = first.header.shared();
    for f in files {
        for ((field, theirs), (_, mine)) in f.header.shared().into_iter().zip(&ours) {
            if &theirs != mine {
                return Err(MergeError::Disagree {
                    file: f.name.clone(),
                    first: first.name.clone(),
                    field,
                    theirs,
                    ours: mine.clone(),
                });
            }
        }
    }
    let h = &first.header;
    let n = h.shards;
    let mut by_shard: Vec<Option<&ShardFile>> = vec![None; n];
    for f in files {
        let k = f.header.shard;
        let shard = Shard { index: k, count: n };
        if k == 0 || k > n {
            return Err(MergeError::Line {
                file: f.name.clone(),
                line: 1,
                column: 1,
                message: format!("shard: expected 1 ≤ K ≤ {n}, found {k}"),
            });
        }
        if let Some(other) = by_shard[k - 1] {
            return Err(MergeError::Duplicate { file: f.name.clone(), other: other.name.clone(), shard });
        }
        by_shard[k - 1] = Some(f);
    }
    let given = || files.iter().map(|f| format!("{} {}/{n}", f.name, f.header.shard)).collect::<Vec<_>>().join(", ");
    if let Some(k) = by_shard.iter().position(Option::is_none) {
        return Err(MergeError::Missing { shard: Shard { index: k + 1, count: n }, given: given() });
    }
    let mut outcomes = Vec::with_capacity(h.variants * h.margins.len());
    let mut per_shard: Vec<std::vec::IntoIter<Outcome>> = Vec::with_capacity(n);
    for f in by_shard.into_iter().flatten() {
        per_shard.push(shard_outcomes(f, h)?.into_iter());
    }
    // Variant i is shard (i mod N)'s next one: interleaved back into the single run's order.
    for i in 0..h.variants {
        outcomes.extend(per_shard[i % n].by_ref().take(h.margins.len()));
    }
    let refusals = h.loader_refusals.iter().map(|r| (r.margin, r.reason.clone())).collect();
    Ok(Merged { header: h.clone(), outcomes, refusals })
}

/// The outcomes of one shard, checked against its share of the sweep of `h`.
fn shard_outcomes(f: &ShardFile, h: &ShardHeader) -> Result<Vec<Outcome>, MergeError> {
    let shard = Shard { index: f.header.shard, count: h.shards };
    let expected = shard.variants(h.variants);
    let patient_error = |line: usize, message: String| MergeError::Patient { file: f.name.clone(), line, message };
    if f.header.patients != expected.len() {
        return Err(patient_error(
            1,
            format!(
                "patients: shard {shard} of {} variants has {} patients, the header says {}",
                h.variants,
                expected.len(),
                f.header.patients
            ),
        ));
    }
    let mut out = Vec::with_capacity(expected.len() * h.margins.len());
    for (k, &want) in expected.iter().enumerate() {
        let Some((line, p)) = f.patients.get(k) else {
            let last = f.patients.last().map_or(1, |(l, _)| *l);
            return Err(patient_error(
                last,
                format!("variant {want} is missing: shard {shard} ends after {} of its {} patients", k, expected.len()),
            ));
        };
        if p.variant != want {
            let why = if f.patients[..k].iter().any(|(_, q)| q.variant == p.variant) {
                "a duplicate".to_string()
            } else if !shard.takes(p.variant) || p.variant >= h.variants {
                format!("not shard {shard}'s (of {} variants)", h.variants)
            } else {
                "out of order".to_string()
            };
            return Err(patient_error(*line, format!("variant: expected {want}, found {}: {why}", p.variant)));
        }
        if p.sex != Sex::of_variant(p.variant) {
            return Err(patient_error(
                *line,
                format!("sex: variant {} is a {:?}", p.variant, Sex::of_variant(p.variant)),
            ));
        }
        let margins: Vec<f64> = p.runs.iter().map(|r| r.margin).collect();
        if margins != h.margins {
            return Err(patient_error(
                *line,
                format!("runs: margins {margins:?}, expected one run at each of the header's {:?}", h.margins),
            ));
        }
        for r in &p.runs {
            out.push(r.outcome(p.variant, p.sex).map_err(|m| patient_error(*line, m))?);
        }
    }
    if let Some((line, p)) = f.patients.get(expected.len()) {
        return Err(patient_error(
            *line,
            format!("variant {}: shard {shard} has only {} patients, all given above", p.variant, expected.len()),
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_partition_the_variants() {
        assert_eq!(Shard::parse("2/3"), Ok(Shard { index: 2, count: 3 }));
        for bad in ["0/3", "4/3", "1", "a/3", "1/0", "-1/3", "1/3/4"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        // 10 variants over 3 shards: 0 3 6 9 | 1 4 7 | 2 5 8, by hand.
        let parts: Vec<Vec<usize>> = (1..=3).map(|k| Shard { index: k, count: 3 }.variants(10)).collect();
        assert_eq!(parts, vec![vec![0, 3, 6, 9], vec![1, 4, 7], vec![2, 5, 8]]);
        assert_eq!(Shard { index: 5, count: 5 }.variants(3), Vec::<usize>::new());
    }

    fn header(k: usize, n: usize, variants: usize, margins: &[f64]) -> ShardHeader {
        ShardHeader {
            schema_version: 2,
            record: HeaderTag::Header,
            scene: "s.yaml".into(),
            scene_sha256: "ab".into(),
            version: "0".into(),
            seed: 3,
            variants,
            margins: margins.to_vec(),
            scene_margin: 2.0,
            spread: Spread::Wide,
            place: true,
            loader_refusals: vec![LoaderRefusal { margin: 3.0, reason: "holder.hole_radius: x".into() }],
            shard: k,
            shards: n,
            patients: Shard { index: k, count: n }.variants(variants).len(),
        }
    }

    /// Outcomes with awkward floats, a failure, a placement and a refused search.
    fn outcome(variant: usize, margin: f64) -> Outcome {
        let placed = PlacementRun {
            placement: Some(Placement { x: 0.1 + 0.2, y: -1e-17, height: 12.5, yaw: 0.3_f64.to_radians(), tilt: 0.0 }),
            limits: vec![(Adjustment::Height, true), (Adjustment::Tilt, false)],
            tried: 7,
            refused: 2,
            best_kind: None,
        };
        let (result, placement) = if variant % 2 == 0 {
            let s = Success {
                min_clearance: Some(std::f64::consts::PI / 1.3),
                closest: Some(["swab_tip".into(), "tongue".into()]),
                duration_s: 54.830_000_000_000_01,
            };
            (Ok(s), Some(placed))
        } else {
            let f = Failure {
                index: 3,
                step: "insert".into(),
                kind: "no_placement",
                reason: "best candidate (x): 1.87 mm".into(),
            };
            (Err(f), Some(PlacementRun { placement: None, best_kind: Some(BEST_REFUSED), ..placed }))
        };
        Outcome { variant, sex: Sex::of_variant(variant), margin, result, placement, elapsed_s: 0.0 }
    }

    fn shard_text(k: usize, n: usize, variants: usize, margins: &[f64]) -> String {
        let h = header(k, n, variants, margins);
        let outcomes: Vec<Outcome> = Shard { index: k, count: n }
            .variants(variants)
            .into_iter()
            .flat_map(|v| margins.iter().map(move |&m| outcome(v, m)))
            .collect();
        let mut lines = vec![serde_json::to_string(&h).unwrap()];
        lines.extend(patient_lines(2, &outcomes).iter().map(|p| serde_json::to_string(p).unwrap()));
        lines.join("\n") + "\n"
    }

    #[test]
    fn shards_written_and_read_back_are_the_outcomes_bit_for_bit() {
        let margins = [1.0, 2.0, 3.0];
        let files: Vec<ShardFile> = [3, 1, 2]
            .into_iter()
            .map(|k| parse_shard(&format!("s{k}"), &shard_text(k, 3, 5, &margins), 2).unwrap())
            .collect();
        let merged = merge(&files).unwrap();
        let expected: Vec<Outcome> = (0..5).flat_map(|v| margins.iter().map(move |&m| outcome(v, m))).collect();
        assert_eq!(merged.outcomes, expected);
        assert_eq!(merged.refusals, vec![(3.0, "holder.hole_radius: x".to_string())]);
    }

    #[test]
    fn shards_that_do_not_fit_are_refused_by_name() {
        let m = [2.0];
        let parse = |name: &str, text: &str| parse_shard(name, text, 2).unwrap();
        let good = |k| parse(&format!("s{k}"), &shard_text(k, 2, 3, &m));
        let err = |files: &[ShardFile]| merge(files).unwrap_err().to_string();
        let mut other = header(2, 2, 3, &m);
        other.spread = Spread::Clinic;
        let mut text = serde_json::to_string(&other).unwrap();
        text.push('\n');
        text.push_str(shard_text(2, 2, 3, &m).lines().nth(1).unwrap());
        assert_eq!(
            err(&[good(1), parse("odd", &text)]),
            "odd: `spread` is \"clinic\", but s1's is \"wide\": the shards are not of one sweep"
        );
        assert_eq!(err(&[good(1)]), "shard 2/2 is missing (given: s1 1/2)");
        assert_eq!(err(&[good(2), good(2), good(1)]), "s2 and s2 are both shard 2/2");
        // Shard 1 of 2 over 3 variants is 0 and 2: variant 1's line is not its.
        let swapped = shard_text(1, 2, 3, &m).replace("\"variant\":2", "\"variant\":1");
        assert_eq!(
            err(&[parse("sw", &swapped), good(2)]),
            "sw:3: variant: expected 2, found 1: not shard 1/2's (of 3 variants)"
        );
        let e = parse_shard("bad", "{\"schema_version\": 2, \"record\": \"patient\"}", 2).unwrap_err().to_string();
        assert!(e.starts_with("bad:1:") && e.contains("unknown variant `patient`"), "{e}");
        let e = parse_shard("old", &shard_text(1, 1, 1, &m), 3).unwrap_err().to_string();
        assert_eq!(e, "old:1:1: schema_version: expected 3, found 2");
    }
}
