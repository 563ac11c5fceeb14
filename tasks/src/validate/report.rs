//! What the validator reports: every violation with its time, and summary statistics.
//!
//! JSON (serde) keys, as `swabplan validate --json` prints them:
//! - `valid`: no violations;
//! - `violations`: `[{t, t_end?, kind, what, value, limit, pair?}]`, ordered by kind group then
//!   time (see [`ViolationKind`] for each kind's `what`, `value` and `limit`);
//! - `summary`: see [`Summary`].

use serde::Serialize;

/// The kind of a violation: the check that failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ViolationKind {
    /// `what` = `alphaK`; value = |α| (rad), limit = the section's limit (rad).
    AngleLimit,
    /// `what` = `stage`; value = the position (mm), limit = the travel end it passes (mm).
    StageTravel,
    /// `what` = the cable; value = |speed| over `[t, t_end]` (mm/s), limit = max_speed.
    CableSpeed,
    /// `what` = the cable; value = |acceleration| at row `t` (mm/s²), limit = max_accel.
    CableAccel,
    /// `what` = a cable or `stage`: the first or last row does not start or stop from rest: the
    /// acceleration with the robot held still before the start / after the end exceeds the
    /// limit; value and limit as for the acceleration kinds.
    NotAtRest,
    /// `what` = a cable or `stage`: the first row of a schedule that continues another does not
    /// continue it: the acceleration across the join (the continued schedule's interval before
    /// it, then this one's first) exceeds the limit; value and limit as for the acceleration
    /// kinds.
    NotContinuous,
    /// `what` = an angle column, a cable or `stage`: the first row is not the continued
    /// schedule's row at the join; value = |difference| (rad or mm), limit = the tolerance.
    Jump,
    /// `what` = `stage`; value = |speed| over `[t, t_end]` (mm/s), limit = the stage max_speed.
    StageSpeed,
    /// `what` = `stage`; value = |acceleration| at `t` (mm/s²), limit = the stage max_accel.
    StageAccel,
    /// `what` = the cable; value = |listed − cable_map(angles)| (mm), limit = the tolerance.
    CableLength,
    /// `what` = `<cable>_steps`; value = listed steps, limit = the steps the listed length gives.
    MotorSteps,
    /// A part penetrates an obstacle or another part between `t` and `t_end`; `pair` = the two
    /// names, value = the signed distance at the failing state (mm, ≤ 0), limit = the margin.
    Collision,
    /// A pair comes closer than the margin; value = the distance (mm), limit = the margin.
    Margin,
    /// An allowed contact presses deeper than its allowance; value = the slack (mm, < 0),
    /// limit = 0.
    Allowance,
    /// The certified check could not prove the motion free within its budget (it grazes the
    /// margin); value and limit null.
    UnprovenClearance,
    /// A row's state could not be checked for clearance (outside the angle or stage limits, or
    /// the model refused it); `what` says why.
    ClearanceUnchecked,
    /// The swab's end (the tool's origin when nothing is held) moves faster than the mouth
    /// zone's cap over `[t, t_end]` with either row in the zone; value = its speed (mm/s),
    /// limit = the cap.
    MouthSpeed,
    /// Some point of the tool or the held swab moves faster than the cap near the face over
    /// `[t, t_end]`; `what` gives the distance from the head; value = the speed bound (mm/s),
    /// limit = the cap at that distance.
    FaceSpeed,
    /// `what` = the region: the schedule is in contact at this tick, the contacts file has no
    /// row for it; value = the recomputed press (mm), limit null.
    ContactMissing,
    /// `what` = the region: the contacts file has a row at a tick the schedule is not in
    /// contact (or not with a sampled region); value = the listed press (mm), limit null.
    ContactExtra,
    /// `what` = the listed region and stroke, and the recomputed ones: the tick's contact is
    /// with another region or in another block; value and limit null.
    ContactBlock,
    /// `what` = the region; value = |listed − recomputed| press (mm), limit = the tolerance.
    ContactPress,
    /// `what` = the region; value = |listed force − stiffness × listed press| (N), limit = the
    /// tolerance.
    ContactForce,
    /// `what` = the region; value = the listed force (N), limit = the listed abort force (N):
    /// the force is not below it.
    AboveAbortForce,
    /// `what` = the region; value = the listed abort force (N), limit = the task's
    /// `abort_force_n` for the region (N).
    AbortForceLimit,
    /// `what` = `t`: two consecutive rows are not one control period apart (a row is missing);
    /// value = the interval `[t, t_end]` (s), limit = the period (s).
    Gap,
}

impl ViolationKind {
    /// The snake_case name used in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::AngleLimit => "angle_limit",
            Self::StageTravel => "stage_travel",
            Self::CableSpeed => "cable_speed",
            Self::CableAccel => "cable_accel",
            Self::NotAtRest => "not_at_rest",
            Self::NotContinuous => "not_continuous",
            Self::Jump => "jump",
            Self::StageSpeed => "stage_speed",
            Self::StageAccel => "stage_accel",
            Self::CableLength => "cable_length",
            Self::MotorSteps => "motor_steps",
            Self::Collision => "collision",
            Self::Margin => "margin",
            Self::Allowance => "allowance",
            Self::UnprovenClearance => "unproven_clearance",
            Self::ClearanceUnchecked => "clearance_unchecked",
            Self::MouthSpeed => "mouth_speed",
            Self::FaceSpeed => "face_speed",
            Self::ContactMissing => "contact_missing",
            Self::ContactExtra => "contact_extra",
            Self::ContactBlock => "contact_block",
            Self::ContactPress => "contact_press",
            Self::ContactForce => "contact_force",
            Self::AboveAbortForce => "above_abort_force",
            Self::AbortForceLimit => "abort_force_limit",
            Self::Gap => "gap",
        }
    }
}

/// One violation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    /// Time (s): the row, or the start of the interval.
    pub t: f64,
    /// End of the interval (s) for interval checks (speeds, clearance); for row checks, the last
    /// row of a run of rows failing the same way (one violation for the run, its value the
    /// worst; at most `RUN_GAP_ROWS`, 10, passing rows between two failing ones), absent for a
    /// single row.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_end: Option<f64>,
    /// For a run of row checks: how many of its rows fail (absent for a single row).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rows: Option<usize>,
    pub kind: ViolationKind,
    /// The cable, angle column, `stage`, or `part / other` for clearance.
    pub what: String,
    /// The measured value (units of the kind), null when there is none.
    pub value: Option<f64>,
    /// The limit it is measured against, null when there is none.
    pub limit: Option<f64>,
    /// For clearance kinds: the robot or swab part, then the obstacle group or other part.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pair: Option<[String; 2]>,
}

/// The largest use of one limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Peak {
    /// The cable (or `stage`).
    pub what: String,
    pub value: f64,
    pub limit: f64,
    /// value / limit (≤ 1 when the limit holds).
    pub ratio: f64,
    /// The row (acceleration) or interval start (speed), s.
    pub t: f64,
}

/// The smallest certified clearance and where.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MinClearance {
    /// Smallest clearance over the checked states (mm; negative = penetration).
    pub mm: f64,
    /// The motion between rows at `t` and `t_end` (s) where it is.
    pub t: f64,
    pub t_end: f64,
    /// The closest pair at the nearer end of that motion, when known.
    pub pair: Option<[String; 2]>,
}

/// Summary statistics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Duration (s): the last row's time.
    pub duration: f64,
    pub rows: usize,
    /// Motions between consecutive rows given to the certified check.
    pub motions_checked: usize,
    /// Collision states the certified check evaluated in all.
    pub clearance_checks: usize,
    /// The margin every pair not allowed to touch must keep (mm).
    pub margin: f64,
    pub min_clearance: Option<MinClearance>,
    pub peak_cable_speed: Option<Peak>,
    pub peak_cable_accel: Option<Peak>,
    pub peak_stage_speed: Option<Peak>,
    pub peak_stage_accel: Option<Peak>,
    /// The swab end's speed in the mouth zone against its cap (absent when it never enters).
    pub peak_mouth_speed: Option<Peak>,
    /// The tool and swab's speed bound near the face against the cap there, over the intervals
    /// faster than the rule's floor (absent when none comes within the rule's reach, or the
    /// rule is not checked).
    pub peak_face_speed: Option<Peak>,
    /// Largest |listed − recomputed| cable length (mm).
    pub max_cable_length_error: f64,
    /// Checks that could not be made (a cable without drive limits, say).
    pub unchecked: Vec<String>,
    /// For a schedule that continues another: the join's time in it and the largest change of
    /// speed across the join (`value` mm/s on `what`, `limit` = its max_accel × the interval,
    /// `t` = 0); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub continues_at: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_jump: Option<Peak>,
    /// With a contacts file: the contact ticks recomputed from the schedule, and the file's
    /// largest force against its abort force (`what` the region, `value` N, `limit` the abort
    /// force, `t` its tick); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_ticks: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_contact_force: Option<Peak>,
}

/// The validator's verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidationReport {
    pub valid: bool,
    pub violations: Vec<Violation>,
    pub summary: Summary,
}

/// Keeps the peak of the largest ratio.
pub(crate) fn keep_peak(slot: &mut Option<Peak>, what: &str, value: f64, limit: f64, t: f64) {
    let ratio = value / limit;
    if slot.as_ref().is_none_or(|p| ratio > p.ratio) {
        *slot = Some(Peak { what: what.to_string(), value, limit, ratio, t });
    }
}
