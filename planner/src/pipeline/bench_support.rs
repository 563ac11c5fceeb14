//! A small fixed query set from a scene's landmarks, for benchmarks and examples.

use nalgebra::{Point3, Vector3};

use super::endpoints::{GoalSpec, StartSpec, ToolRegion};
use crate::scene::Scene;

/// Distance of the swab tip's end from the mouth centre in the approach pose (mm): outside the
/// mouth zone (20 mm in front of the centre), so the approach itself is not slowed.
pub const APPROACH_STANDOFF: f64 = 30.0;

/// The tool pose that holds the swab on the mouth corridor's axis, its tip `standoff` mm in front
/// of the mouth centre: tool axis along the corridor, 1 mm and 5° tolerance.
pub fn mouth_approach(scene: &Scene, standoff: f64) -> ToolRegion {
    let lm = &scene.head.landmarks;
    let dir: Vector3<f64> = lm.corridor_direction.into_inner();
    // How far the swab's tip end lies along the tool axis from the tool origin.
    let reach = (scene.swab.tool_from_swab * Point3::new(0.0, 0.0, scene.swab.length)).z;
    let tip = lm.corridor_point(-standoff);
    ToolRegion {
        position: tip - dir * reach,
        axis: Some(dir),
        position_tolerance: 1.0,
        axis_tolerance: 5f64.to_radians(),
    }
}

/// One benchmark query.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedQuery {
    pub name: &'static str,
    pub start: StartSpec,
    pub goal: GoalSpec,
    pub attached: bool,
}

/// The fixed query set: park → the approach pose (swab held) at three standoffs, the first
/// being [`APPROACH_STANDOFF`]; then the approach pose back to a tool pose 60 mm lower (swab held,
/// a bent robot).
pub fn bench_queries(scene: &Scene) -> Vec<NamedQuery> {
    let mut out = Vec::new();
    for (name, standoff) in
        [("park-to-mouth", APPROACH_STANDOFF), ("park-to-mouth-far", 60.0), ("park-to-mouth-near", 22.0)]
    {
        out.push(NamedQuery {
            name,
            start: StartSpec::SceneStart,
            goal: GoalSpec::Tool(mouth_approach(scene, standoff)),
            attached: true,
        });
    }
    let mut low = mouth_approach(scene, 80.0);
    low.position.z -= 60.0;
    low.axis = None;
    out.push(NamedQuery {
        name: "park-to-below-mouth",
        start: StartSpec::SceneStart,
        goal: GoalSpec::Tool(low),
        attached: true,
    });
    out
}
