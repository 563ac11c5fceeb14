//! The planning space: the bending angles within their limits, plus the insertion stage's travel
//! where the scene has one (as the last coordinate), with a metric that bounds how far any point
//! of the robot (and what it holds) can move.

/// A configuration: one angle per section (rad), then the stage position (mm) if there is one.
pub type Config = Vec<f64>;

/// Bounds and metric of the configuration space.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanningSpace {
    /// Lower bound of each coordinate.
    pub lower: Vec<f64>,
    /// Upper bound of each coordinate.
    pub upper: Vec<f64>,
    /// Weight of each coordinate in the metric: a lever arm (mm/rad) for an angle, 1 for the
    /// stage (mm/mm). With `kinematics::forward::lever_arms` as the angle weights, the distance
    /// between two configurations bounds the displacement of every robot point along the
    /// straight segment between them.
    pub weights: Vec<f64>,
}

impl PlanningSpace {
    /// Number of coordinates.
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// Weighted L1 distance: an upper bound on any point's travel from `a` to `b` (mm).
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).zip(&self.weights).map(|((x, y), w)| w * (x - y).abs()).sum()
    }

    /// The point a fraction `t` of the way from `a` to `b`.
    pub fn interpolate(&self, a: &[f64], b: &[f64], t: f64) -> Config {
        a.iter().zip(b).map(|(x, y)| x + (y - x) * t).collect()
    }

    /// Whether `q` lies within the bounds (and has the right dimension).
    pub fn contains(&self, q: &[f64]) -> bool {
        q.len() == self.dim() && q.iter().zip(&self.lower).zip(&self.upper).all(|((v, lo), hi)| *v >= *lo && *v <= *hi)
    }

    /// `q` clamped into the bounds.
    pub fn clamp(&self, q: &[f64]) -> Config {
        q.iter().zip(&self.lower).zip(&self.upper).map(|((v, lo), hi)| v.clamp(*lo, *hi)).collect()
    }

    /// The vertices of `path` with a piece of positive length between each two: a vertex at no
    /// distance from the one kept before it is dropped (the pieces the time scaling times and
    /// the final certification proves).
    pub fn distinct_vertices<'p>(&self, path: &'p [Config]) -> Vec<&'p Config> {
        let mut vertices: Vec<&Config> = Vec::with_capacity(path.len());
        for q in path {
            match vertices.last() {
                Some(last) if self.distance(last, q) <= 0.0 => {}
                _ => vertices.push(q),
            }
        }
        vertices
    }
}

/// What the planners ask of the world. Implemented by the collision model (certified), and by
/// simple test worlds.
pub trait Validity {
    /// Whether the configuration keeps the required clearance (margin) from everything it may
    /// not touch.
    fn is_valid(&self, q: &[f64]) -> bool;

    /// Clearance beyond the required margin (mm): ≥ 0 when valid. Every configuration within
    /// this distance (in the space's metric) of `q` is valid too.
    fn free_radius(&self, q: &[f64]) -> f64;

    /// Whether the whole straight segment from `a` to `b` is valid, proven (not sampled).
    fn motion_is_valid(&self, a: &[f64], b: &[f64]) -> bool;
}
