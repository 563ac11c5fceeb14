//! Reading one task entry's free YAML parameters into a typed [`Step`].

use std::collections::BTreeMap;

use nalgebra::{Point3, Vector3};
use serde_yaml::Value;

use super::{
    BreakParams, InsertParams, MoveTarget, Region, SampleParams, Step, StepKind, TaskError, TaskStep, MAX_ABORT_FORCE_N,
};

type Params = BTreeMap<String, Value>;

/// The reader of one entry: knows its index and kind for the error messages.
struct Reader<'a> {
    index: usize,
    kind: StepKind,
    params: &'a Params,
}

impl<'a> Reader<'a> {
    fn bad(&self, field: &str, what: impl Into<String>) -> TaskError {
        TaskError::BadParam { index: self.index, kind: self.kind, field: field.into(), what: what.into() }
    }

    /// Rejects every key not in `allowed` (a misspelt key would silently take the default).
    fn only(&self, allowed: &[&str]) -> Result<(), TaskError> {
        match self.params.keys().find(|k| !allowed.contains(&k.as_str())) {
            Some(field) => Err(TaskError::UnknownParam {
                index: self.index,
                kind: self.kind,
                field: field.clone(),
                expected: if allowed.is_empty() {
                    "no parameters".into()
                } else {
                    allowed.iter().map(|a| format!("`{a}`")).collect::<Vec<_>>().join(", ")
                },
            }),
            None => Ok(()),
        }
    }

    fn number(&self, field: &str, v: &Value) -> Result<f64, TaskError> {
        // Within 10 m or 10 000 of any unit, as every number of a scene file
        // (files::values::Finite): a step's lengths, angles, forces and seconds are all far
        // below it.
        match v.as_f64() {
            Some(x) if files::values::Finite::accepts(x) => Ok(x),
            Some(x) => Err(self
                .bad(field, format!("expected a finite number from -10000 to 10000, got {}", files::values::Shown(x)))),
            None => Err(self.bad(field, "expected a finite number")),
        }
    }

    /// An optional number with `check` (a description of the accepted range when it fails).
    fn num_or(&self, field: &str, default: f64, check: (fn(f64) -> bool, &str)) -> Result<f64, TaskError> {
        let x = match self.params.get(field) {
            Some(v) => self.number(field, v)?,
            None => return Ok(default),
        };
        if check.0(x) {
            Ok(x)
        } else {
            Err(self.bad(field, format!("expected {}, got {x}", check.1)))
        }
    }

    fn vector(&self, field: &str, v: &Value) -> Result<Vector3<f64>, TaskError> {
        let seq = v.as_sequence().ok_or_else(|| self.bad(field, "expected a list [x, y, z]"))?;
        if seq.len() != 3 {
            return Err(self.bad(field, format!("expected 3 numbers [x, y, z], got {}", seq.len())));
        }
        let mut out = Vector3::zeros();
        for (i, x) in seq.iter().enumerate() {
            out[i] = self.number(field, x)?;
        }
        Ok(out)
    }

    fn direction(&self, field: &str, v: &Value) -> Result<Vector3<f64>, TaskError> {
        let d = self.vector(field, v)?;
        if d.norm() < 1e-9 {
            return Err(self.bad(field, "expected a non-zero direction"));
        }
        Ok(d.normalize())
    }
}

const POSITIVE: (fn(f64) -> bool, &str) = (|x| x > 0.0, "a number > 0");
const NON_NEGATIVE: (fn(f64) -> bool, &str) = (|x| x >= 0.0, "a number ≥ 0");

pub(super) fn step(index: usize, s: &TaskStep) -> Result<Step, TaskError> {
    let Some(kind) = StepKind::parse(&s.kind) else {
        return Err(TaskError::UnknownKind { index, kind: s.kind.clone() });
    };
    let r = Reader { index, kind, params: &s.params };
    match kind {
        StepKind::Grasp => r.only(&[]).map(|_| Step::Grasp),
        StepKind::Retract => r.only(&[]).map(|_| Step::Retract),
        StepKind::Tube => r.only(&[]).map(|_| Step::Tube),
        StepKind::Release => r.only(&[]).map(|_| Step::Release),
        StepKind::Park => r.only(&[]).map(|_| Step::Park),
        StepKind::Insert => {
            r.only(&["standoff"])?;
            Ok(Step::Insert(InsertParams {
                standoff: r.num_or("standoff", InsertParams::default().standoff, POSITIVE)?,
            }))
        }
        StepKind::Sample => sample(&r),
        StepKind::Break => {
            r.only(&["angle_deg", "direction"])?;
            let d = BreakParams::default();
            let angle =
                r.num_or("angle_deg", d.angle.to_degrees(), (|x| x > 0.0 && x < 90.0, "an angle in (0, 90) deg"))?;
            let direction = s.params.get("direction").map(|v| r.direction("direction", v)).transpose()?;
            Ok(Step::Break(BreakParams { angle: angle.to_radians(), direction }))
        }
        StepKind::Move => {
            r.only(&["to"])?;
            let to = s.params.get("to").ok_or_else(|| TaskError::MissingParam { index, kind, field: "to".into() })?;
            move_target(&r, to).map(Step::Move)
        }
        StepKind::Dwell => {
            r.only(&["seconds"])?;
            let v = s.params.get("seconds").ok_or_else(|| TaskError::MissingParam {
                index,
                kind,
                field: "seconds".into(),
            })?;
            let seconds = r.number("seconds", v)?;
            if seconds < 0.0 {
                return Err(r.bad("seconds", format!("expected a number ≥ 0, got {seconds}")));
            }
            Ok(Step::Dwell { seconds })
        }
    }
}

fn sample(r: &Reader) -> Result<Step, TaskError> {
    r.only(&[
        "regions",
        "strokes",
        "stroke_length",
        "press_depth",
        "press_force_n",
        "min_stroke_length",
        "abort_force_n",
    ])?;
    let d = SampleParams::default();
    let regions = match r.params.get("regions") {
        None => d.regions,
        Some(v) => {
            let seq = v.as_sequence().ok_or_else(|| r.bad("regions", "expected a list of region names"))?;
            let mut out = Vec::with_capacity(seq.len());
            for (i, x) in seq.iter().enumerate() {
                let field = format!("regions[{i}]");
                let name = x.as_str().ok_or_else(|| r.bad(&field, "expected a region name"))?;
                let region = Region::parse(name).ok_or_else(|| {
                    r.bad(
                        &field,
                        format!("unknown region `{name}`; expected {}", Region::ALL.map(Region::name).join(", ")),
                    )
                })?;
                if out.contains(&region) {
                    return Err(r.bad(&field, format!("region `{name}` is listed twice")));
                }
                out.push(region);
            }
            if out.is_empty() {
                return Err(r.bad("regions", "expected at least one region"));
            }
            out
        }
    };
    let strokes = match r.params.get("strokes") {
        None => d.strokes,
        Some(v) => match v.as_u64() {
            Some(n) if (1..=100).contains(&n) => n as u32,
            _ => return Err(r.bad("strokes", "expected a whole number from 1 to 100")),
        },
    };
    let stroke_length = r.num_or("stroke_length", d.stroke_length, POSITIVE)?;
    let press_depth = r.num_or("press_depth", d.press_depth, NON_NEGATIVE)?;
    let abort_force_n = r.num_or(
        "abort_force_n",
        d.abort_force_n,
        (
            |x| x > 0.0 && x <= MAX_ABORT_FORCE_N,
            "a force > 0 and at most 1.4 N (the tolerated 2.4 ± 1.0 N at its lower end)",
        ),
    )?;
    let press_force_n = match r.params.get("press_force_n") {
        None => None,
        Some(_) if r.params.contains_key("press_depth") => {
            return Err(r.bad("press_force_n", "give either `press_depth` (mm) or `press_force_n` (N), not both"))
        }
        Some(v) => {
            let f = r.number("press_force_n", v)?;
            if !(f > 0.0 && f < abort_force_n) {
                return Err(r.bad(
                    "press_force_n",
                    format!("expected a force > 0 and below the abort force ({abort_force_n} N), got {f}"),
                ));
            }
            Some(f)
        }
    };
    // Unless given, the default minimum, or the stroke itself when that is shorter.
    let min_stroke_length = r.num_or("min_stroke_length", d.min_stroke_length.min(stroke_length), POSITIVE)?;
    if min_stroke_length > stroke_length {
        return Err(r.bad(
            "min_stroke_length",
            format!("expected at most the stroke_length ({stroke_length} mm), got {min_stroke_length}"),
        ));
    }
    Ok(Step::Sample(SampleParams {
        regions,
        strokes,
        stroke_length,
        press_depth,
        press_force_n,
        abort_force_n,
        min_stroke_length,
    }))
}

fn move_target(r: &Reader, to: &Value) -> Result<MoveTarget, TaskError> {
    let m = to.as_mapping().ok_or_else(|| r.bad("to", "expected a mapping with `angles_deg` or `position`"))?;
    let mut keys = Vec::new();
    for (k, _) in m {
        let k = k.as_str().ok_or_else(|| r.bad("to", "expected string keys"))?;
        keys.push(k.to_string());
    }
    let get = |k: &str| m.get(k);
    let unknown = |allowed: &[&str]| -> Result<(), TaskError> {
        match keys.iter().find(|k| !allowed.contains(&k.as_str())) {
            Some(k) => Err(r.bad(&format!("to.{k}"), format!("unknown field; expected {}", allowed.join(", ")))),
            None => Ok(()),
        }
    };
    match (get("angles_deg"), get("position")) {
        (Some(a), None) => {
            unknown(&["angles_deg", "stage"])?;
            let seq = a.as_sequence().ok_or_else(|| r.bad("to.angles_deg", "expected a list of angles (deg)"))?;
            let angles =
                seq.iter().map(|x| r.number("to.angles_deg", x).map(f64::to_radians)).collect::<Result<Vec<_>, _>>()?;
            let stage = get("stage").map(|v| r.number("to.stage", v)).transpose()?;
            Ok(MoveTarget::Angles { angles, stage })
        }
        (None, Some(p)) => {
            unknown(&["position", "axis", "axis_tol_deg"])?;
            let position = Point3::from(r.vector("to.position", p)?);
            let tol = match get("axis_tol_deg") {
                Some(v) => {
                    let t = r.number("to.axis_tol_deg", v)?;
                    if !(0.0..=180.0).contains(&t) {
                        return Err(r.bad("to.axis_tol_deg", format!("expected an angle in [0, 180] deg, got {t}")));
                    }
                    t.to_radians()
                }
                None => 5f64.to_radians(),
            };
            let axis = get("axis").map(|v| r.direction("to.axis", v)).transpose()?.map(|a| (a, tol));
            Ok(MoveTarget::ToolPose { position, axis })
        }
        (Some(_), Some(_)) => Err(r.bad("to", "give either `angles_deg` or `position`, not both")),
        (None, None) => Err(r.bad("to", "expected `angles_deg` (a configuration) or `position` (a tool pose)")),
    }
}
