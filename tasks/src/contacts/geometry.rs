//! The press of a schedule row: forward kinematics of the held swab's tip end sphere from the
//! row's angles and stage, against each sampled region's target plane.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

use kinematics::forward;
use planner::scene::task::{Region, Step};
use planner::scene::{SamplingTarget, Scene};

use super::ContactRow;
use crate::schedule::Schedule;
use crate::steps::sample::WINDOW_SHIFTS;

/// What decides contact at one region.
#[derive(Debug, Clone, PartialEq)]
pub struct RegionContact {
    pub region: Region,
    pub target: SamplingTarget,
    /// N/mm (`head.tissue`).
    pub stiffness_n_per_mm: f64,
    /// The least abort force of the `sample` steps wiping it (N).
    pub abort_force_n: f64,
    /// How far along the target plane from T the tip's centre may be and still be wiping this
    /// region (mm): half the longest stroke, the largest window shift and the tip's radius.
    pub reach_mm: f64,
}

/// The sampled regions of a scene, as contact sees them.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactModel {
    pub regions: Vec<RegionContact>,
    /// The swab tip's radius (mm).
    pub tip_radius: f64,
    /// The tool frame to the tip end sphere's centre.
    tool_from_centre: Isometry3<f64>,
}

impl ContactModel {
    /// The regions of every `sample` step of the scene's task, each once (the first listing's
    /// order), with the least abort force and the longest stroke of the steps that list it.
    pub fn of_scene(scene: &Scene) -> Self {
        let mut regions: Vec<RegionContact> = Vec::new();
        let r = scene.swab.tip_radius;
        let window = WINDOW_SHIFTS.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let lm = &scene.head.landmarks;
        for step in &scene.task {
            let Step::Sample(p) = step else { continue };
            for &region in &p.regions {
                let reach = 0.5 * p.stroke_length + window + r;
                match regions.iter_mut().find(|c| c.region == region) {
                    Some(c) => {
                        c.abort_force_n = c.abort_force_n.min(p.abort_force_n);
                        c.reach_mm = c.reach_mm.max(reach);
                    }
                    None => regions.push(RegionContact {
                        region,
                        target: *match region {
                            Region::PosteriorWall => &lm.posterior_wall,
                            Region::TonsilLeft => &lm.tonsil_left,
                            Region::TonsilRight => &lm.tonsil_right,
                        },
                        stiffness_n_per_mm: scene.head.params.tissue.stiffness(region),
                        abort_force_n: p.abort_force_n,
                        reach_mm: reach,
                    }),
                }
            }
        }
        let s = &scene.swab;
        let along = Translation3::new(0.0, 0.0, s.length - s.tip_radius);
        let tool_from_centre = s.tool_from_swab * Isometry3::from_parts(along, UnitQuaternion::identity());
        Self { regions, tip_radius: r, tool_from_centre }
    }

    /// The tip end sphere's centre (world, mm) at `angles` and `stage`.
    pub fn tip_centre(
        &self,
        scene: &Scene,
        angles: &[f64],
        stage: f64,
    ) -> Result<Point3<f64>, kinematics::KinematicsError> {
        let robot = &scene.robot;
        let world_from_tool = scene.world_from_base_at(stage)
            * forward::base_from_tip(robot, angles)?
            * robot.tip_from_tool().copied().unwrap_or_default();
        Ok(world_from_tool * self.tool_from_centre * Point3::origin())
    }

    /// The region in contact with a tip centred at `centre`, and the press (mm): the deepest
    /// press among the regions within reach; `None` when no press is positive.
    pub fn contact_at(&self, centre: &Point3<f64>) -> Option<(&RegionContact, f64)> {
        let mut best: Option<(&RegionContact, f64)> = None;
        for c in &self.regions {
            let d = centre - c.target.point;
            let height = c.target.normal.dot(&d);
            let along = (d - c.target.normal.into_inner() * height).norm();
            let press = self.tip_radius - height;
            if press > 0.0 && along <= c.reach_mm && best.is_none_or(|(_, p)| press > p) {
                best = Some((c, press));
            }
        }
        best
    }

    /// Every contact tick of `schedule`, numbered in blocks: consecutive rows at one region.
    pub fn contacts(&self, scene: &Scene, schedule: &Schedule) -> Result<Vec<ContactRow>, kinematics::KinematicsError> {
        let mut out: Vec<ContactRow> = Vec::new();
        // (row index, region) of the last contact, to number the blocks.
        let mut last: Option<(usize, Region)> = None;
        let mut stroke = 0;
        if self.regions.is_empty() {
            return Ok(out);
        }
        for (i, row) in schedule.rows.iter().enumerate() {
            let centre = self.tip_centre(scene, &row.angles, row.stage.unwrap_or(0.0))?;
            let Some((c, press)) = self.contact_at(&centre) else { continue };
            if let Some((j, region)) = last {
                if j + 1 != i || region != c.region {
                    stroke += 1;
                }
            }
            last = Some((i, c.region));
            out.push(ContactRow {
                t: row.t,
                stroke,
                region: c.region,
                press_mm: press,
                force_n: c.stiffness_n_per_mm * press,
                abort_force_n: c.abort_force_n,
            });
        }
        Ok(out)
    }
}
