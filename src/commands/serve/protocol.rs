//! The service's requests and answers, as typed JSON (serde), and their JSON Schema.
//!
//! Every request is one object with a `type` and an optional `id` (a string or an integer,
//! echoed in its answer); unknown fields are refused. Every answer carries `schema_version`,
//! the request's `id` when it was readable, and either the request's `type` with its result or
//! an `error`. README.md's "Planning service" section lists every key.

use std::borrow::Cow;

use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Deserializer, Serialize};

/// A request's `id`: echoed as given.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Id {
    Integer(i64),
    Text(String),
}

/// Declares the one-name enum of a `type` field, so that the struct refuses any other name and
/// its schema says `"enum": [name]`.
macro_rules! tag {
    ($tag:ident, $name:literal) => {
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
        pub enum $tag {
            #[serde(rename = $name)]
            Tag,
        }
    };
}

tag!(PlanTag, "plan");
tag!(ConfirmTag, "confirm");
tag!(AbortTag, "abort");
tag!(ForceTag, "force");
tag!(HoldTag, "hold");
tag!(ResumeTag, "resume");
tag!(HeadTag, "head");
tag!(ShutdownTag, "shutdown");

/// The request types, in the order the README lists them.
pub const TYPES: [&str; 8] = ["plan", "confirm", "abort", "force", "hold", "resume", "head", "shutdown"];

/// Reads a number and checks it, so that a bad value is refused at its own line and column.
fn checked<'de, D: Deserializer<'de>>(d: D, ok: fn(f64) -> bool, expected: &'static str) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() && ok(v) {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!("expected {expected}, got {v}")))
    }
}

/// Largest time a request may name (s): a day; a plan is minutes long.
pub const MAX_TIME_S: f64 = 86_400.0;
/// Largest head position component (mm) and angle (deg) a head update may report.
pub const MAX_POSITION_MM: f64 = 10_000.0;
pub const MAX_ANGLE_DEG: f64 = 360.0;
/// Bounds of the head update's `uncertainty` and `mouth_opening_mm` (mm, deg).
pub const MAX_UNCERTAINTY_MM: f64 = 100.0;
pub const MAX_UNCERTAINTY_DEG: f64 = 90.0;
pub const MAX_MOUTH_OPENING_MM: f64 = 100.0;
/// Largest force a `force` request may report (N).
pub const MAX_FORCE_N: f64 = 10_000.0;

/// A time in the current schedule (s, from its first row): finite, 0 to [`MAX_TIME_S`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Time(pub f64);

impl<'de> Deserialize<'de> for Time {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        checked(d, |v| (0.0..=MAX_TIME_S).contains(&v), "a time from 0 to 86400 s").map(Time)
    }
}

impl JsonSchema for Time {
    fn schema_name() -> Cow<'static, str> {
        "Time".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "type": "number", "minimum": 0.0, "maximum": MAX_TIME_S,
            "description": "s in the current schedule, from its first row" })
    }
}

/// A measured force (N): positive, at most [`MAX_FORCE_N`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Force(pub f64);

impl<'de> Deserialize<'de> for Force {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        checked(d, |v| v > 0.0 && v <= MAX_FORCE_N, "a force above 0 and at most 10000 N").map(Force)
    }
}

impl JsonSchema for Force {
    fn schema_name() -> Cow<'static, str> {
        "Force".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({ "type": "number", "exclusiveMinimum": 0.0, "maximum": MAX_FORCE_N, "description": "N" })
    }
}

/// A head pose `[x, y, z, roll_deg, pitch_deg, yaw_deg]`: `world_from_head` as a scene's
/// `head.pose` (`position` mm, `rpy_deg`: R = Rz(yaw)·Ry(pitch)·Rx(roll)), with the head
/// block's `pitch_deg` and `yaw_deg` 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadPose(pub [f64; 6]);

impl<'de> Deserialize<'de> for HeadPose {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = <[f64; 6]>::deserialize(d)?;
        for (i, x) in v.iter().enumerate() {
            let (limit, what) = if i < 3 { (MAX_POSITION_MM, "mm") } else { (MAX_ANGLE_DEG, "deg") };
            if !(x.is_finite() && x.abs() <= limit) {
                return Err(serde::de::Error::custom(format!(
                    "[{i}]: expected a finite number from -{limit} to {limit} {what}, got {x}"
                )));
            }
        }
        Ok(HeadPose(v))
    }
}

impl JsonSchema for HeadPose {
    fn schema_name() -> Cow<'static, str> {
        "HeadPose".into()
    }
    fn json_schema(_: &mut SchemaGenerator) -> Schema {
        json_schema!({
            "type": "array", "minItems": 6, "maxItems": 6,
            "prefixItems": [
                { "type": "number", "minimum": -MAX_POSITION_MM, "maximum": MAX_POSITION_MM },
                { "type": "number", "minimum": -MAX_POSITION_MM, "maximum": MAX_POSITION_MM },
                { "type": "number", "minimum": -MAX_POSITION_MM, "maximum": MAX_POSITION_MM },
                { "type": "number", "minimum": -MAX_ANGLE_DEG, "maximum": MAX_ANGLE_DEG },
                { "type": "number", "minimum": -MAX_ANGLE_DEG, "maximum": MAX_ANGLE_DEG },
                { "type": "number", "minimum": -MAX_ANGLE_DEG, "maximum": MAX_ANGLE_DEG }
            ],
            "description": "world_from_head: [x, y, z] mm, [roll, pitch, yaw] deg (R = Rz(yaw) Ry(pitch) Rx(roll))"
        })
    }
}

impl HeadPose {
    /// `world_from_head` (mm, rad inside).
    pub fn world_from_head(&self) -> nalgebra::Isometry3<f64> {
        let [x, y, z, r, p, w] = self.0;
        nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(x, y, z),
            nalgebra::UnitQuaternion::from_euler_angles(r.to_radians(), p.to_radians(), w.to_radians()),
        )
    }
}

/// A bounded non-negative number (mm or deg) of a head update.
macro_rules! bounded {
    ($name:ident, $max:expr, $low_open:expr, $what:literal) => {
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $name(pub f64);

        impl<'de> Deserialize<'de> for $name {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                checked(d, |v| (if $low_open { v > 0.0 } else { v >= 0.0 }) && v <= $max, $what).map($name)
            }
        }

        impl JsonSchema for $name {
            fn schema_name() -> Cow<'static, str> {
                stringify!($name).into()
            }
            fn json_schema(_: &mut SchemaGenerator) -> Schema {
                if $low_open {
                    json_schema!({ "type": "number", "exclusiveMinimum": 0.0, "maximum": $max, "description": $what })
                } else {
                    json_schema!({ "type": "number", "minimum": 0.0, "maximum": $max, "description": $what })
                }
            }
        }
    };
}

bounded!(UncertaintyMm, MAX_UNCERTAINTY_MM, false, "a position error from 0 to 100 mm");
bounded!(UncertaintyDeg, MAX_UNCERTAINTY_DEG, false, "an angle error from 0 to 90 deg");
bounded!(MouthOpening, MAX_MOUTH_OPENING_MM, true, "a mouth opening above 0 and at most 100 mm");

/// A head update's `uncertainty` (the error of the reported pose).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HeadUncertainty {
    pub position_mm: UncertaintyMm,
    pub angle_deg: UncertaintyDeg,
}

/// Plans the scene's task from its start (the robot at park).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[allow(dead_code, reason = "`type` and `id` are checked by serde; the id is taken from the line's JSON value")]
pub struct PlanRequest {
    #[serde(rename = "type")]
    pub kind: PlanTag,
    #[serde(default)]
    pub id: Option<Id>,
}

/// Opens the gate before `insert` (the operator's check is done).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[allow(dead_code, reason = "`type` and `id` are checked by serde; the id is taken from the line's JSON value")]
pub struct ConfirmRequest {
    #[serde(rename = "type")]
    pub kind: ConfirmTag,
    #[serde(default)]
    pub id: Option<Id>,
}

/// The certified retreat from the current schedule at `t`.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[allow(dead_code, reason = "`type` and `id` are checked by serde; the id is taken from the line's JSON value")]
pub struct AbortRequest {
    #[serde(rename = "type")]
    pub kind: AbortTag,
    #[serde(default)]
    pub id: Option<Id>,
    pub t: Time,
}

/// The force limit was exceeded at `t`: an abort from motion.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[allow(dead_code, reason = "`type` and `id` are checked by serde; the id is taken from the line's JSON value")]
pub struct ForceRequest {
    #[serde(rename = "type")]
    pub kind: ForceTag,
    #[serde(default)]
    pub id: Option<Id>,
    pub t: Time,
    pub force_n: Force,
}

/// Stop along the path from `t` and wait.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[allow(dead_code, reason = "`type` and `id` are checked by serde; the id is taken from the line's JSON value")]
pub struct HoldRequest {
    #[serde(rename = "type")]
    pub kind: HoldTag,
    #[serde(default)]
    pub id: Option<Id>,
    pub t: Time,
}

/// Carry on from where the hold rests.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[allow(dead_code, reason = "`type` and `id` are checked by serde; the id is taken from the line's JSON value")]
pub struct ResumeRequest {
    #[serde(rename = "type")]
    pub kind: ResumeTag,
    #[serde(default)]
    pub id: Option<Id>,
}

/// A head update: where the head was at `t` (the current schedule's time).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[allow(dead_code, reason = "`type` and `id` are checked by serde; the id is taken from the line's JSON value")]
pub struct HeadRequest {
    #[serde(rename = "type")]
    pub kind: HeadTag,
    #[serde(default)]
    pub id: Option<Id>,
    pub t: Time,
    pub pose: HeadPose,
    /// The reported pose's error; without it, the scene's head `uncertainty`.
    #[serde(default)]
    pub uncertainty: Option<HeadUncertainty>,
    /// The mouth opening now (mm); without it, unchanged.
    #[serde(default)]
    pub mouth_opening_mm: Option<MouthOpening>,
}

/// Answer, flush and exit 0.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
#[allow(dead_code, reason = "`type` and `id` are checked by serde; the id is taken from the line's JSON value")]
pub struct ShutdownRequest {
    #[serde(rename = "type")]
    pub kind: ShutdownTag,
    #[serde(default)]
    pub id: Option<Id>,
}

/// A parsed request.
#[derive(Debug, Clone)]
pub enum Request {
    Plan,
    Confirm,
    Abort { t: f64 },
    Force { t: f64, force_n: f64 },
    Hold { t: f64 },
    Resume,
    Head(HeadRequest),
    Shutdown,
}

#[cfg(test)]
impl Request {
    /// The request's `type`.
    pub fn name(&self) -> &'static str {
        match self {
            Request::Plan => "plan",
            Request::Confirm => "confirm",
            Request::Abort { .. } => "abort",
            Request::Force { .. } => "force",
            Request::Hold { .. } => "hold",
            Request::Resume => "resume",
            Request::Head(_) => "head",
            Request::Shutdown => "shutdown",
        }
    }
}

/// Every request, for the schema only (the reader parses each type on its own, so that an
/// error names its line and column).
#[derive(JsonSchema)]
#[serde(untagged)]
#[allow(dead_code)]
pub enum AnyRequest {
    Plan(PlanRequest),
    Confirm(ConfirmRequest),
    Abort(AbortRequest),
    Force(ForceRequest),
    Hold(HoldRequest),
    Resume(ResumeRequest),
    Head(HeadRequest),
    Shutdown(ShutdownRequest),
}

// ---------------------------------------------------------------------------------------------
// Answers.

/// What kind of error an error answer is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ErrorKind {
    /// The line is not a valid request, or not one the service's state allows.
    InvalidRequest,
    /// No plan, retreat, stop or resumption was found (the reason says why).
    NoSolution,
    /// Something that should not fail did (a file could not be written...).
    Internal,
    /// The answer is not built: a head update while idle, held or retreating.
    NotBuilt,
}

#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ErrorBody {
    pub kind: ErrorKind,
    /// `line N, column C: field: what was expected` (column left out when the problem is the
    /// request against the service's state rather than its text).
    pub message: String,
}

/// `{schema_version, id?, error}`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ErrorAnswer {
    pub schema_version: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    pub error: ErrorBody,
}

/// The gate before `insert`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GateJson {
    /// Start of the current schedule's `insert` step (s); `null` when none is left.
    pub t: Option<f64>,
    /// Whether `confirm` has opened it.
    pub open: bool,
}

/// The `type` of a schedule's answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ScheduleKind {
    Plan,
    Resume,
}

/// The `type` of a retreat's answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RetreatKind {
    Abort,
    Force,
}

/// The answer to `plan` and to `resume`: the schedule written, which becomes the current one.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ScheduleAnswer {
    pub schema_version: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    #[serde(rename = "type")]
    pub kind: ScheduleKind,
    /// The schedule's CSV.
    pub out: String,
    pub duration_s: f64,
    pub rows: usize,
    /// Steps of the task planned (`plan`) or left (`resume`).
    pub steps: usize,
    pub gate: GateJson,
    /// The service's settings (`--seed`, `--latency-ms`, `--head-speed-mm-s`).
    pub service: ServiceJson,
}

/// The service's settings, as an answer reports them.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ServiceJson {
    pub seed: u64,
    pub latency_ms: f64,
    pub head_speed_mm_s: f64,
}

/// The answer to `confirm`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConfirmAnswer {
    pub schema_version: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    #[serde(rename = "type")]
    pub kind: ConfirmTag,
    pub gate: GateJson,
    /// The gate was already open (or no `insert` is left): nothing changed.
    pub already_open: bool,
}

/// The abort's stop, as the `abort` command prints it.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StopJson {
    /// `at_rest`, `braking` or `schedule`.
    pub by: String,
    pub time_s: f64,
    pub distance_mm: f64,
    pub displacement_bound_mm: f64,
    pub speed_mm_s: f64,
}

impl From<&tasks::abort::StopSummary> for StopJson {
    fn from(s: &tasks::abort::StopSummary) -> Self {
        let by = match s.by {
            tasks::abort::StopBy::AtRest => "at_rest",
            tasks::abort::StopBy::Braking => "braking",
            tasks::abort::StopBy::Schedule => "schedule",
        };
        Self {
            by: by.into(),
            time_s: s.time_s,
            distance_mm: s.distance_mm,
            displacement_bound_mm: s.displacement_bound_mm,
            speed_mm_s: s.speed_mm_s,
        }
    }
}

/// A leg of a retreat, as the `abort` command prints it.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LegJson {
    pub label: String,
    pub step: String,
    pub duration_s: f64,
    pub displacement_bound_mm: f64,
    pub tip_travel_mm: f64,
}

/// Why a retreat was planned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Why {
    /// An `abort` request.
    Requested,
    /// A `force` request: the measured force exceeded the limit.
    ForceExceeded,
}

/// The answer to `abort` and `force`: the `abort` command's JSON, with its path and why.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RetreatAnswer {
    pub schema_version: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    #[serde(rename = "type")]
    pub kind: RetreatKind,
    pub why: Why,
    /// `force` only: the force reported (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_n: Option<f64>,
    /// Whether it retreated from where a hold rests (`t` is then the request's, not used).
    pub from_hold: bool,
    pub success: bool,
    pub from_step: String,
    /// The time retreated from, snapped to its tick (s, the schedule it was planned on).
    pub at: f64,
    pub holding: String,
    pub duration_s: f64,
    pub min_clearance: f64,
    pub stop: StopJson,
    pub legs: Vec<LegJson>,
    pub rows: usize,
    pub out: String,
}

/// The answer to `hold`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HoldAnswer {
    pub schema_version: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    #[serde(rename = "type")]
    pub kind: HoldTag,
    /// The time held from, snapped to its tick (s).
    pub at: f64,
    pub from_step: String,
    pub stop: StopJson,
    /// When it rests (s, `at` + the stop's time).
    pub rest_t: f64,
    /// The stop's schedule (continuing the current one at `at`).
    pub out: String,
    pub rows: usize,
}

/// A head update's decision (the replan decisions, cheapest first).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Decision {
    Continue,
    Replanned,
    Reanchored,
    RetreatAndRetry,
    Abort,
}

/// The answer to a head update that was decided: `{schema_version, decision, t,
/// certified_until, reason, out, margin_mm}`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HeadAnswer {
    pub schema_version: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    #[serde(rename = "type")]
    pub kind: HeadTag,
    pub decision: Decision,
    pub t: f64,
    pub certified_until: f64,
    pub reason: String,
    /// The schedule written for the decision (none for `continue`).
    pub out: Option<String>,
    /// The margin the certificate keeps from the grown head (mm): the scene's, or less for an
    /// abort that escapes (`tasks::replan`).
    pub margin_mm: f64,
}

/// The answer to a head update replaced, before it was started, by a newer one.
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SupersededAnswer {
    pub schema_version: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    #[serde(rename = "type")]
    pub kind: HeadTag,
    /// Always true: this update was not decided.
    pub superseded: bool,
    /// The input line of the newer update that replaced it.
    pub by_line: usize,
}

/// The answer to `shutdown` (and the last line at end of input).
#[derive(Debug, Clone, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ShutdownAnswer {
    pub schema_version: u32,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    #[serde(rename = "type")]
    pub kind: ShutdownTag,
    /// Lines answered before this one.
    pub answered: usize,
    /// Whether it answers the end of the input rather than a request.
    pub end_of_input: bool,
}

/// Every answer, for the schema.
#[derive(JsonSchema)]
#[serde(untagged)]
#[allow(dead_code)]
pub enum AnyAnswer {
    Error(ErrorAnswer),
    Schedule(ScheduleAnswer),
    Confirm(ConfirmAnswer),
    Retreat(RetreatAnswer),
    Hold(HoldAnswer),
    Head(HeadAnswer),
    Superseded(SupersededAnswer),
    Shutdown(ShutdownAnswer),
}

/// The protocol's JSON Schema: `$defs/AnyRequest` a request, `$defs/AnyAnswer` an answer.
pub fn json_schema() -> serde_json::Value {
    let mut generator = schemars::generate::SchemaSettings::draft2020_12().into_generator();
    let request = generator.subschema_for::<AnyRequest>();
    let answer = generator.subschema_for::<AnyAnswer>();
    let defs = generator.take_definitions(true);
    serde_json::json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "swabplan serve",
        "description": "One request per input line, one answer per output line. A request validates against `request`, an answer against `answer`.",
        "properties": { "request": request.to_value(), "answer": answer.to_value() },
        "$defs": defs,
    })
}
