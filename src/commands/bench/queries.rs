//! `bench --queries FILE`: the queries file (YAML), read into the same start and goal types
//! the built-in queries use (`planner::pipeline::{StartSpec, GoalSpec, ToolRegion}`), every
//! problem reported as `FILE:LINE:COLUMN: field.path: what was expected`.
//!
//! ```yaml
//! queries:
//!   - name: park-to-bent            # letters, digits, `-`, `_`, `.`; unique
//!     start: park                   # or { angles_deg: [...], stage: MM }; default park
//!     goal: { angles_deg: [20, 0, 10, 0], stage: 40 }   # or { tool: REGION } or { swab_tip: REGION }
//!     attached: false               # the swab is held; default false
//!     expect: solved                # or no_solution
//! ```
//! REGION: `{ position: [x, y, z], axis: [ux, uy, uz], position_tolerance: 1, axis_tolerance_deg: 5 }`
//! (world frame, mm; `axis` optional).

use std::fmt;
use std::path::Path;

use files::values::{AngleDeg, Finite, Positive, Vec3};
use files::FileError;
use nalgebra::Point3;
use planner::pipeline::{GoalSpec, StartSpec, ToolRegion};
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;

/// What a query should give: every run solved, or none.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Expect {
    Solved,
    NoSolution,
}

/// One benchmark query, from the fixed set or a queries file.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchQuery {
    pub name: String,
    pub start: StartSpec,
    pub goal: GoalSpec,
    /// The swab is held.
    pub attached: bool,
    /// `None` for the fixed set, which states no expectation.
    pub expect: Option<Expect>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct QueriesFile {
    queries: Vec<QueryFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct QueryFile {
    name: String,
    #[serde(default)]
    start: StartFile,
    goal: GoalFile,
    #[serde(default)]
    attached: bool,
    expect: Expect,
}

/// `park` or `{ angles_deg, stage }`.
#[derive(Default)]
enum StartFile {
    #[default]
    Park,
    Angles(AnglesFile),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AnglesFile {
    angles_deg: Vec<AngleDeg>,
    #[serde(default)]
    stage: Option<Finite>,
}

impl<'de> Deserialize<'de> for StartFile {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Start;
        impl<'de> Visitor<'de> for Start {
            type Value = StartFile;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("`park` or a mapping { angles_deg: [...], stage: MM }")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<StartFile, E> {
                if v == "park" {
                    Ok(StartFile::Park)
                } else {
                    Err(E::custom(format_args!("expected `park` or {{ angles_deg: [...], stage: MM }}, got `{v}`")))
                }
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<StartFile, A::Error> {
                AnglesFile::deserialize(de::value::MapAccessDeserializer::new(map)).map(StartFile::Angles)
            }
        }
        d.deserialize_any(Start)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GoalFile {
    #[serde(default)]
    angles_deg: Option<Vec<AngleDeg>>,
    #[serde(default)]
    stage: Option<Finite>,
    #[serde(default)]
    tool: Option<RegionFile>,
    #[serde(default)]
    swab_tip: Option<RegionFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RegionFile {
    position: Vec3,
    #[serde(default)]
    axis: Option<Vec3>,
    #[serde(default = "one_mm")]
    position_tolerance: Positive,
    #[serde(default = "five_deg")]
    axis_tolerance_deg: Positive,
}

fn one_mm() -> Positive {
    Positive(1.0)
}

fn five_deg() -> Positive {
    Positive(5.0)
}

/// Angles in degrees (the stage appended in mm when given) as the pipeline takes them.
fn config(angles_deg: &[AngleDeg], stage: Option<Finite>) -> Vec<f64> {
    angles_deg.iter().map(|a| a.0.to_radians()).chain(stage.map(|s| s.0)).collect()
}

/// Reads a queries file.
pub fn load(file: &Path) -> Result<Vec<BenchQuery>, FileError> {
    let text = files::read_text(file)?;
    let parsed: QueriesFile = files::parse_yaml(&text, file)?;
    let bad = |path: String, message: &str| FileError::new(file, path, message).located_in(&text);
    if parsed.queries.is_empty() {
        return Err(bad("queries".into(), "expected at least one query"));
    }
    let mut out: Vec<BenchQuery> = Vec::new();
    for (i, q) in parsed.queries.into_iter().enumerate() {
        let at = |field: &str| format!("queries[{i}].{field}");
        // The name is a value of OMPL's log (an enum value, `|`-separated) and a JSON key.
        let plain = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
        if q.name.is_empty() || !q.name.chars().all(plain) {
            return Err(bad(at("name"), "expected a name of letters, digits, `-`, `_` and `.`"));
        }
        if out.iter().any(|o| o.name == q.name) {
            return Err(bad(at("name"), &format!("expected a name not used before, `{}` is", q.name)));
        }
        let start = match q.start {
            StartFile::Park => StartSpec::SceneStart,
            StartFile::Angles(a) => StartSpec::Config(config(&a.angles_deg, a.stage)),
        };
        let g = q.goal;
        let goal = match (g.angles_deg, g.tool, g.swab_tip) {
            (Some(a), None, None) => GoalSpec::Config(config(&a, g.stage)),
            (None, Some(r), None) => {
                GoalSpec::Tool(region(&r).ok_or_else(|| bad(at("goal.tool.axis"), "expected a non-zero direction"))?)
            }
            (None, None, Some(r)) => GoalSpec::SwabTip(
                region(&r).ok_or_else(|| bad(at("goal.swab_tip.axis"), "expected a non-zero direction"))?,
            ),
            _ => return Err(bad(at("goal"), "expected exactly one of `angles_deg`, `tool` and `swab_tip`")),
        };
        if g.stage.is_some() && !matches!(goal, GoalSpec::Config(_)) {
            return Err(bad(at("goal.stage"), "expected `stage` only beside `angles_deg`"));
        }
        // A swab-tip goal holds the swab whatever `attached` says (as `plan --to-swab-tip`).
        let attached = q.attached || matches!(goal, GoalSpec::SwabTip(_));
        out.push(BenchQuery { name: q.name, start, goal, attached, expect: Some(q.expect) });
    }
    Ok(out)
}

/// The region, or `None` for a zero axis.
fn region(r: &RegionFile) -> Option<ToolRegion> {
    let axis = match r.axis {
        Some(a) => {
            let v = a.to_vector();
            if v.norm() < 1e-9 {
                return None;
            }
            Some(v.normalize())
        }
        None => None,
    };
    let p = r.position.to_vector();
    Some(ToolRegion {
        position: Point3::new(p.x, p.y, p.z),
        axis,
        position_tolerance: r.position_tolerance.0,
        axis_tolerance: r.axis_tolerance_deg.0.to_radians(),
    })
}
