//! Start and goal checks shared by the planners.

use crate::space::{PlanningSpace, Validity};

use super::counted::Counted;
use super::query::{check_query, PlanError, Query};

/// Checks the query's shape, the start, and the goals; returns the indices of the valid goals
/// (in the caller's order). Goals outside the bounds or in collision are skipped; it is an error
/// only if none is left.
pub(crate) fn valid_goals<V: Validity + ?Sized>(
    space: &PlanningSpace,
    world: &mut Counted<'_, V>,
    query: &Query,
) -> Result<Vec<usize>, PlanError> {
    check_query(space, query)?;
    if !space.contains(&query.start) {
        return Err(PlanError::StartInvalid { reason: Some("outside the bounds of the planning space".into()) });
    }
    if !world.is_valid(&query.start) {
        return Err(PlanError::StartInvalid { reason: None });
    }
    let mut out_of_bounds = 0;
    let mut valid = Vec::with_capacity(query.goal.configs().len());
    for (i, g) in query.goal.configs().iter().enumerate() {
        if !space.contains(g) {
            out_of_bounds += 1;
        } else if world.is_valid(g) {
            valid.push(i);
        }
    }
    if valid.is_empty() {
        let n = query.goal.configs().len();
        let reason =
            (out_of_bounds > 0).then(|| format!("{out_of_bounds} of {n} outside the bounds of the planning space"));
        return Err(PlanError::GoalInvalid { reason });
    }
    Ok(valid)
}

/// Distance from `q` to the nearest of the given goals.
#[inline]
pub(crate) fn goal_distance(space: &PlanningSpace, query: &Query, goals: &[usize], q: &[f64]) -> f64 {
    goals.iter().map(|&g| space.distance(q, &query.goal.configs()[g])).fold(f64::INFINITY, f64::min)
}
