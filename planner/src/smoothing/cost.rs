//! The smoothness cost of a knot sequence: squared differences of the knots, each coordinate
//! weighted by the space's metric weight (so rad and mm are compared as robot-point travel).
//!
//! The sequence is extended by repeating the first and the last knot once: "the first two knots
//! equal the start, the last two equal the goal", i.e. the path starts and ends at rest.

use crate::space::{Config, PlanningSpace};

/// Stencils of the `order`-th difference over the extended sequence of `n` knots: each row lists
/// (knot index, coefficient), the duplicated end knots mapped back onto the real first/last knot.
pub(crate) fn difference_rows(n: usize, order: usize) -> Vec<Vec<(usize, f64)>> {
    let coefficients: &[f64] = match order {
        2 => &[1.0, -2.0, 1.0],
        3 => &[-1.0, 3.0, -3.0, 1.0],
        _ => &[],
    };
    if n == 0 || coefficients.is_empty() {
        return Vec::new();
    }
    let extended = n + 2;
    let width = coefficients.len();
    // Extended index e ↦ knot clamp(e − 1).
    let knot = |e: usize| e.saturating_sub(1).min(n - 1);
    (0..(extended + 1).saturating_sub(width))
        .map(|start| {
            let mut row: Vec<(usize, f64)> = Vec::with_capacity(width);
            for (k, &c) in coefficients.iter().enumerate() {
                let i = knot(start + k);
                match row.iter_mut().find(|(j, _)| *j == i) {
                    Some(entry) => entry.1 += c,
                    None => row.push((i, c)),
                }
            }
            row.retain(|(_, c)| *c != 0.0);
            row
        })
        .filter(|row| !row.is_empty())
        .collect()
}

fn difference_cost(space: &PlanningSpace, knots: &[Config], order: usize) -> f64 {
    let rows = difference_rows(knots.len(), order);
    let mut total = 0.0;
    for (j, w) in space.weights.iter().enumerate() {
        for row in &rows {
            let d: f64 = row.iter().map(|&(i, c)| c * knots[i].get(j).copied().unwrap_or(0.0)).sum();
            total += (w * d).powi(2);
        }
    }
    total
}

/// Σ over the extended knots and the coordinates of (w_j · second difference)² (mm²): the
/// discrete acceleration cost the QP minimises.
pub fn acceleration_cost(space: &PlanningSpace, knots: &[Config]) -> f64 {
    difference_cost(space, knots, 2)
}

/// Σ over the extended knots and the coordinates of (w_j · third difference)² (mm²): the discrete
/// jerk cost.
pub fn jerk_cost(space: &PlanningSpace, knots: &[Config]) -> f64 {
    difference_cost(space, knots, 3)
}
