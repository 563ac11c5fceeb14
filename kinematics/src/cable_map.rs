//! The cable map: every cable's length from the bending angles, its Jacobian, and the angles
//! back from measured lengths.
//!
//! A cable tied at the distal disk of section k runs through sections 1..=k; over each it spans
//! the sheet (as N straight chords) and the connector. Its length is the sum of those spans, so a
//! distal cable's length depends on every proximal angle (pass-through coupling).
//!
//! Every function taking angles wants one per section and returns
//! [`KinematicsError::AngleCount`] otherwise, as [`crate::forward`]'s do.

use nalgebra::DMatrix;

use crate::error::KinematicsError;
use crate::robot::Robot;
use crate::section::{cable_span_derivative, cable_span_length};
use crate::small_angle::sinc;

/// Length of cable `cable` (index into `robot.cables()`) at `angles` (mm).
#[inline]
pub fn cable_length(robot: &Robot, angles: &[f64], cable: usize) -> Result<f64, KinematicsError> {
    robot.check_angle_count(angles)?;
    Ok(cable_length_unchecked(robot, angles, cable))
}

/// [`cable_length`] for angles known to be one per section.
#[inline]
pub(crate) fn cable_length_unchecked(robot: &Robot, angles: &[f64], cable: usize) -> f64 {
    debug_assert_eq!(angles.len(), robot.dof());
    let last = robot.cables()[cable].section;
    robot.sections()[..=last]
        .iter()
        .zip(angles)
        .enumerate()
        .map(|(j, (s, &a))| cable_span_length(s, a, robot.offset(cable, j)))
        .sum()
}

/// Length of each cable of the straight robot (mm).
pub fn straight_lengths(robot: &Robot) -> Vec<f64> {
    robot.cables().iter().map(|c| robot.sections()[..=c.section].iter().map(|s| s.straight_length()).sum()).collect()
}

/// Lengths of all cables, in the robot's cable order, written into `out` (cleared first, and left
/// empty on an error).
pub fn cable_lengths_into(robot: &Robot, angles: &[f64], out: &mut Vec<f64>) -> Result<(), KinematicsError> {
    // Emptied first, so that a refused call leaves no stale lengths behind.
    out.clear();
    robot.check_angle_count(angles)?;
    // Each section's chord factor sinc(α/2N) is shared by every cable passing it: compute it
    // once per section, then each cable is a sum of products.
    const STACK: usize = 16;
    let n = robot.dof();
    let mut stack = [0.0; STACK];
    let mut heap = Vec::new();
    let factors: &mut [f64] = if n <= STACK {
        &mut stack[..n]
    } else {
        heap.resize(n, 0.0);
        &mut heap
    };
    for ((f, s), &a) in factors.iter_mut().zip(robot.sections()).zip(angles) {
        *f = sinc(a / (2.0 * f64::from(s.spans)));
    }
    // A cable ends on one of the robot's sections (a model invariant), so `..=cable.section`
    // is within the `n` angles checked above.
    out.extend(robot.cables().iter().enumerate().map(|(c, cable)| {
        let mut total = 0.0;
        for j in 0..=cable.section {
            let s = &robot.sections()[j];
            total += (s.arc_length - robot.offset(c, j) * angles[j]) * factors[j] + s.connector;
        }
        total
    }));
    Ok(())
}

/// Lengths of all cables, in the robot's cable order (mm).
pub fn cable_lengths(robot: &Robot, angles: &[f64]) -> Result<Vec<f64>, KinematicsError> {
    let mut out = Vec::with_capacity(robot.cables().len());
    cable_lengths_into(robot, angles, &mut out)?;
    Ok(out)
}

/// Change of every cable's length from the straight robot (mm; negative = shortened).
pub fn cable_deltas(robot: &Robot, angles: &[f64]) -> Result<Vec<f64>, KinematicsError> {
    Ok(cable_lengths(robot, angles)?.iter().zip(straight_lengths(robot)).map(|(l, l0)| l - l0).collect())
}

/// ∂(cable length)/∂α: cables × sections (mm/rad). Zero where a cable does not pass a section.
pub fn cable_jacobian(robot: &Robot, angles: &[f64]) -> Result<DMatrix<f64>, KinematicsError> {
    robot.check_angle_count(angles)?;
    let n = robot.dof();
    let mut jac = DMatrix::zeros(robot.cables().len(), n);
    for (c, cable) in robot.cables().iter().enumerate() {
        for (j, (s, &a)) in robot.sections()[..=cable.section].iter().zip(angles).enumerate() {
            jac[(c, j)] = cable_span_derivative(s, a, robot.offset(c, j));
        }
    }
    Ok(jac)
}

/// The angles recovered from measured cable lengths.
#[derive(Debug, Clone, PartialEq)]
pub struct CableInverse {
    pub angles: Vec<f64>,
    /// Largest |model length − measured length| over all cables (mm).
    pub residual: f64,
}

/// Grid used to bracket each section's angle before Newton refinement.
const SCAN_POINTS: usize = 64;

/// Recovers the angles from absolute cable lengths (robot cable order), section by section from
/// the base: the cables that end on a section fix its angle once the proximal angles are known.
/// Fails when a cable's length is off the fitted model by more than `tolerance` mm (a slack or
/// over-tight cable), or when the fitted angle is beyond the section's limit.
pub fn angles_from_lengths(robot: &Robot, lengths: &[f64], tolerance: f64) -> Result<CableInverse, KinematicsError> {
    let cables = robot.cables();
    if lengths.len() != cables.len() {
        return Err(KinematicsError::CableCount { expected: cables.len(), got: lengths.len() });
    }
    if let Some(i) = lengths.iter().position(|l| !(l.is_finite() && *l > 0.0)) {
        return Err(KinematicsError::BadCableLength { index: i + 1 });
    }
    let mut angles = Vec::with_capacity(robot.dof());
    for (j, section) in robot.sections().iter().enumerate() {
        // What each cable ending here must span over this section alone.
        let targets: Vec<(usize, f64)> = cables
            .iter()
            .enumerate()
            .filter(|(_, c)| c.section == j)
            .map(|(c, _)| {
                let proximal: f64 = robot.sections()[..j]
                    .iter()
                    .zip(&angles)
                    .enumerate()
                    .map(|(i, (s, &a))| cable_span_length(s, a, robot.offset(c, i)))
                    .sum();
                (c, lengths[c] - proximal)
            })
            .collect();
        let cost = |a: f64| -> f64 {
            targets.iter().map(|&(c, t)| (cable_span_length(section, a, robot.offset(c, j)) - t).powi(2)).sum()
        };
        // Bracket on a grid a little past the limit (so that a beyond-limit request is named as
        // such, not as an inconsistency), then Gauss-Newton.
        let range = (section.limit * 1.25).min(std::f64::consts::PI * f64::from(section.spans) * 0.99);
        let mut best = (f64::INFINITY, 0.0);
        for k in 0..=SCAN_POINTS {
            let a = -range + 2.0 * range * k as f64 / SCAN_POINTS as f64;
            let c = cost(a);
            if c < best.0 {
                best = (c, a);
            }
        }
        let mut a = best.1;
        for _ in 0..50 {
            let (mut g, mut h) = (0.0, 0.0);
            for &(c, t) in &targets {
                let off = robot.offset(c, j);
                let r = cable_span_length(section, a, off) - t;
                let d = cable_span_derivative(section, a, off);
                g += r * d;
                h += d * d;
            }
            if h <= 0.0 {
                break;
            }
            let step = (g / h).clamp(-0.2, 0.2);
            a = (a - step).clamp(-range, range);
            if step.abs() < 1e-15 {
                break;
            }
        }
        angles.push(a);
    }
    // Report the worst cable against the fitted angles, then the limits.
    let mut residual = 0.0f64;
    let mut worst: Option<(usize, f64)> = None;
    for (c, &l) in lengths.iter().enumerate() {
        let e = cable_length_unchecked(robot, &angles, c) - l;
        if e.abs() > residual {
            residual = e.abs();
            worst = Some((c, e));
        }
    }
    if let Some((c, e)) = worst.filter(|_| residual > tolerance) {
        return Err(KinematicsError::InconsistentCables {
            cable: cables[c].name.clone(),
            section: cables[c].section + 1,
            // Measured minus model: positive means the cable is longer than the shape allows.
            excess: -e,
            tolerance,
            state: if e < 0.0 {
                "slack: longer than the shape allows"
            } else {
                "over-tight: shorter than the shape allows"
            },
        });
    }
    for (j, (s, &a)) in robot.sections().iter().zip(&angles).enumerate() {
        if a.abs() > s.limit + 1e-9 {
            return Err(KinematicsError::CablesBeyondLimit {
                section: j + 1,
                angle_deg: a.to_degrees(),
                limit_deg: s.limit.to_degrees(),
            });
        }
    }
    let angles = angles.iter().zip(robot.sections()).map(|(&a, s)| a.clamp(-s.limit, s.limit)).collect();
    Ok(CableInverse { angles, residual })
}
