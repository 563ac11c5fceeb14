//! The candidates of the placement search, in closed form: the yaw and tilt that point the
//! placed stage along the head's corridor, the translation that puts the mouth on the stage's
//! line, fractions of that aim and offsets along the corridor, each clamped to the ranges; and
//! the same aim with the robot bent ([`BENDS_DEG`]): the platform turns only what the bend
//! does not, the translation puts the bent robot's swab tip exactly on the pre-insertion pose.
//!
//! Why bent: the aimed stage line must pass through the mouth, so a face turned by 28° wants
//! the platform 240 mm to the side and yawed 28°, and a chin-down head a mount tilt that swings
//! the tray forward into the patient's chest: the platform cannot, the robot can take part of
//! the turn. The closed form with the stage replaced by the bent swab's axis (a rigid change)
//! makes the pre-insertion pose reachable by construction at that bend, unless a range clamps.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use planner::geometry::Adjustment;
use planner::scene::{Placement, Platform, Scene};

use super::placed_file::snapped;

/// Fractions of the closed-form (yaw, tilt) tried, nominal orientation first.
pub const AIM_FRACTIONS: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];

/// Offsets (mm) of the mouth along the stage's line from the layout's depth, tried at every
/// fraction: 0, nearer, farther.
pub const CORRIDOR_OFFSETS_MM: [f64; 3] = [0.0, -25.0, 25.0];

/// The robot bends tried with the aim (degrees): each pair `[pitch, yaw]` is the swab axis's
/// turn, spread evenly over the two sections of a bending plane (sections 1 and 3 for the
/// first, 2 and 4 for the second, `scenes/robots/cruciform.yaml`'s planes 0° and 90°), so no
/// section bends more than half of it. Both signs of each; the closed form then says how much
/// the platform still turns.
pub const BENDS_DEG: [[f64; 2]; 14] = [
    [0.0, 10.0],
    [0.0, 20.0],
    [0.0, 30.0],
    [0.0, 40.0],
    [10.0, 0.0],
    [20.0, 0.0],
    [10.0, 10.0],
    [10.0, 20.0],
    [10.0, 30.0],
    [10.0, 40.0],
    [20.0, 10.0],
    [20.0, 20.0],
    [20.0, 30.0],
    [20.0, 40.0],
];

/// A range limit that clamped a candidate: the adjustment and which end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    pub adjustment: Adjustment,
    /// `true` at the range's max, `false` at its min.
    pub at_max: bool,
    /// The value wanted before clamping (mm or rad).
    pub wanted: f64,
}

impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (unit, wanted) = (self.adjustment.file_unit(), self.adjustment.to_file_units(self.wanted));
        let end = if self.at_max { "max" } else { "min" };
        write!(f, "{} at its {end} (wanted {wanted:.1} {unit})", self.adjustment.name())
    }
}

/// Where a candidate comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Origin {
    /// The scene's `platform.applied`.
    Recorded,
    /// The file's layout.
    Nominal,
    /// `fraction` of the closed-form aim, the mouth `offset_mm` along the stage's line from the
    /// layout's depth.
    Aim { fraction: f64, offset_mm: f64 },
    /// The aim with the robot bent by `angles_deg` (one per section) at the stage where the
    /// straight robot would be at the pre-insertion pose: the platform turns what is left.
    Bent { angles_deg: [f64; 4] },
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Origin::Recorded => f.write_str("recorded"),
            Origin::Nominal => f.write_str("nominal"),
            Origin::Aim { fraction, offset_mm } => write!(f, "aim x{fraction} offset {offset_mm} mm"),
            Origin::Bent { angles_deg: a } => write!(f, "aim bent [{}, {}, {}, {}] deg", a[0], a[1], a[2], a[3]),
        }
    }
}

/// One placement to try.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    pub origin: Origin,
    pub placement: Placement,
    /// The range limits that clamped it.
    pub clamped: Vec<Limit>,
}

/// The stage's direction in the base frame (base z without a stage).
fn stage_axis(scene: &Scene) -> Vector3<f64> {
    scene.stage.as_ref().map_or_else(Vector3::z, |s| s.direction.into_inner())
}

/// The yaw and tilt (rad, unclamped) that point the placed stage along the corridor
/// `direction` (world): with `R` the layout's `world_from_base` rotation and `s` the stage in
/// the base frame, `Rz(yaw) · R · Ry(tilt) · s = direction`. Rz keeps z, so the tilt solves
/// `(R · Ry(tilt) · s).z = direction.z`, `A cos(tilt − φ) = direction.z − c` (the root
/// nearest 0; the closest reachable elevation when none), then the yaw turns the horizontal
/// part onto the corridor's.
pub fn closed_form_aim(world_from_base: &Isometry3<f64>, stage: &Vector3<f64>, direction: &Vector3<f64>) -> (f64, f64) {
    let r = world_from_base.rotation;
    let (ex, ey, ez) = (r * Vector3::x(), r * Vector3::y(), r * Vector3::z());
    // Ry(t) s = s.y e_y + cos t (s.x e_x + s.z e_z) + sin t (s.z e_x − s.x e_z), in the base.
    let c = stage.y * ey.z;
    let b = stage.x * ex.z + stage.z * ez.z; // cos coefficient
    let a = stage.z * ex.z - stage.x * ez.z; // sin coefficient
    let amp = a.hypot(b);
    let phi = a.atan2(b);
    let tilt = if amp < 1e-12 {
        0.0
    } else {
        let k = ((direction.z - c) / amp).clamp(-1.0, 1.0);
        let d = k.acos();
        let wrap = |t: f64| (t + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        let (t1, t2) = (wrap(phi + d), wrap(phi - d));
        if t1.abs() <= t2.abs() {
            t1
        } else {
            t2
        }
    };
    let u = r * (UnitQuaternion::from_axis_angle(&Vector3::y_axis(), tilt) * stage);
    let yaw = if u.xy().norm() < 1e-9 || direction.xy().norm() < 1e-9 {
        0.0
    } else {
        let y = direction.y.atan2(direction.x) - u.y.atan2(u.x);
        (y + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
    };
    (yaw, tilt)
}

/// The translation (x, y, height) that, with `yaw` and `tilt`, puts `mouth` on the placed
/// stage's line `depth` mm from the base origin: the yaw and tilt turn about the base origin
/// `o`, so the placed origin is `o + t` and `t = mouth − depth · (placed stage axis) − o`.
pub fn corridor_translation(
    world_from_base: &Isometry3<f64>,
    stage: &Vector3<f64>,
    yaw: f64,
    tilt: f64,
    mouth: &Point3<f64>,
    depth: f64,
) -> Vector3<f64> {
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
    let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), tilt);
    let axis = rz * (world_from_base.rotation * (ry * stage));
    mouth.coords - depth * axis - world_from_base.translation.vector
}

/// `p` clamped to the platform's ranges, with the limits that clamped it.
pub fn clamp(platform: &Platform, p: &Placement) -> (Placement, Vec<Limit>) {
    let mut out = *p;
    let mut limits = Vec::new();
    for a in Adjustment::ALL {
        let [lo, hi] = platform.range(a);
        let v = p.get(a);
        if v < lo || v > hi {
            limits.push(Limit { adjustment: a, at_max: v > hi, wanted: v });
        }
        out.set(a, v.clamp(lo, hi));
    }
    (out, limits)
}

/// The candidates for `scene` (as loaded; the head where it is), in the order tried: the
/// recorded placement (or the nominal one) first, then the aimed ones by weighted travel
/// (ties in generation order), near-duplicates (within 0.5 mm and 0.1 deg) dropped.
pub fn candidates(scene: &Scene) -> Vec<Candidate> {
    let platform = &scene.platform;
    let first = if scene.platform.applied != Placement::NOMINAL {
        Candidate { origin: Origin::Recorded, placement: scene.platform.applied, clamped: Vec::new() }
    } else {
        Candidate { origin: Origin::Nominal, placement: Placement::NOMINAL, clamped: Vec::new() }
    };
    let base = &scene.layout.world_from_base;
    let stage = stage_axis(scene);
    let lm = &scene.head.landmarks;
    let (yaw, tilt) = closed_form_aim(base, &stage, &lm.corridor_direction.into_inner());
    // The mouth's depth along the stage's line in the layout (516 mm in clinic.yaml).
    let depth = stage.dot(&(base.inverse() * lm.mouth_centre).coords);
    let mut rest: Vec<Candidate> = Vec::new();
    for fraction in AIM_FRACTIONS {
        for offset_mm in CORRIDOR_OFFSETS_MM {
            let origin = Origin::Aim { fraction, offset_mm };
            let c = aimed(platform, origin, fraction * yaw, fraction * tilt, |yw, tl| {
                corridor_translation(base, &stage, yw, tl, &lm.mouth_centre, depth + offset_mm)
            });
            push_new(&mut rest, &first, c);
        }
    }
    for c in bent_candidates(scene) {
        push_new(&mut rest, &first, c);
    }
    rest.sort_by(|a, b| a.placement.weighted_travel().total_cmp(&b.placement.weighted_travel()));
    let mut all = vec![first];
    all.extend(rest);
    all
}

/// The candidate aimed at `yaw`, `tilt`: the orientation clamped first (the translation
/// follows the orientation used), `translation(yaw, tilt)` for it, the whole clamped and put on
/// the file's grid (so that a placed file reads back as this very placement).
fn aimed(
    platform: &Platform,
    origin: Origin,
    yaw: f64,
    tilt: f64,
    translation: impl Fn(f64, f64) -> Vector3<f64>,
) -> Candidate {
    let (oriented, _) = clamp(platform, &Placement { yaw, tilt, ..Placement::NOMINAL });
    let t = translation(oriented.yaw, oriented.tilt);
    let (placement, clamped) = clamp(platform, &Placement { x: t.x, y: t.y, height: t.z, yaw, tilt });
    Candidate { origin, placement: clamp(platform, &snapped(&placement)).0, clamped }
}

/// Appends `c` unless it is near the first candidate or one already in `rest`.
fn push_new(rest: &mut Vec<Candidate>, first: &Candidate, c: Candidate) {
    if !near(&c.placement, &first.placement) && !rest.iter().any(|r| near(&r.placement, &c.placement)) {
        rest.push(c);
    }
}

/// Whether two placements are within 0.5 mm and 0.1 deg of each other in every adjustment:
/// one of them is enough to try.
fn near(a: &Placement, b: &Placement) -> bool {
    Adjustment::ALL.iter().all(|&k| {
        let tol = if k.is_angle() { 0.1 } else { 0.5 };
        (a.get_in_file_units(k) - b.get_in_file_units(k)).abs() <= tol
    })
}

/// The held swab's tip end and axis in the base frame at stage 0 with the robot at `angles`
/// (rad): the robot's tip, its tool, the swab in the tool, its full length along it (as the
/// steps' swab-tip handle). `None` when the robot has no tool or the angle count is wrong.
fn base_from_swab_tip(scene: &Scene, angles: &[f64]) -> Option<(Point3<f64>, Vector3<f64>)> {
    let tip_from_tool = scene.robot.tip_from_tool()?;
    let along = Isometry3::from_parts(Translation3::new(0.0, 0.0, scene.swab.length), UnitQuaternion::identity());
    let f = kinematics::forward::base_from_tip(&scene.robot, angles).ok()?
        * tip_from_tool
        * scene.swab.tool_from_swab
        * along;
    Some((Point3::from(f.translation.vector), f.rotation * Vector3::z()))
}

/// The insert step's standoff (mm before the mouth centre), the first insert's; `None`
/// without an insert step (nothing to aim for).
fn standoff(scene: &Scene) -> Option<f64> {
    scene.task.iter().find_map(|s| match s {
        planner::scene::task::Step::Insert(p) => Some(p.standoff),
        _ => None,
    })
}

/// The translation that puts base point `q` (stage 0) at world point `p` with `yaw` and `tilt`:
/// the placed base maps `q` to `o + t + Rz(yaw) · R · Ry(tilt) · q`.
fn translation_onto(
    world_from_base: &Isometry3<f64>,
    yaw: f64,
    tilt: f64,
    q: &Vector3<f64>,
    p: &Point3<f64>,
) -> Vector3<f64> {
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
    let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), tilt);
    p.coords - world_from_base.translation.vector - rz * (world_from_base.rotation * (ry * q))
}

/// The bent candidates (see [`BENDS_DEG`]): for each bend and sign, the yaw and tilt that
/// point the bent swab along the corridor, the translation that puts its tip on the
/// pre-insertion pose at the stage where the straight robot's tip is there in the layout,
/// clamped to the ranges. A robot of another section count, without a tool or a stage, or a
/// task without an insert gets none.
pub fn bent_candidates(scene: &Scene) -> Vec<Candidate> {
    let (Some(standoff), Some(stage)) = (standoff(scene), scene.stage.as_ref()) else {
        return Vec::new();
    };
    if scene.robot.sections().len() != 4 {
        return Vec::new();
    }
    let Some((straight_tip, _)) = base_from_swab_tip(scene, &[0.0; 4]) else {
        return Vec::new();
    };
    let base = &scene.layout.world_from_base;
    let dir = stage.direction.into_inner();
    let lm = &scene.head.landmarks;
    let pre = lm.corridor_point(-standoff);
    // The stage at which the straight robot's swab tip is at the pre-insertion depth in the
    // layout (70 mm in clinic.yaml), clamped into its travel.
    let s0 = (dir.dot(&(base.inverse() * pre).coords) - dir.dot(&straight_tip.coords))
        .clamp(stage.travel[0], stage.travel[1]);
    let corridor = lm.corridor_direction.into_inner();
    let mut out = Vec::new();
    for [pitch, yaw] in BENDS_DEG {
        for (sp, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
            if (pitch == 0.0 && sp < 0.0) || (yaw == 0.0 && sy < 0.0) {
                continue; // the same bend twice
            }
            let (p, y) = (sp * pitch / 2.0, sy * yaw / 2.0);
            let angles_deg = [p, y, p, y];
            let angles: Vec<f64> = angles_deg.iter().map(|a: &f64| a.to_radians()).collect();
            let Some((tip, axis)) = base_from_swab_tip(scene, &angles) else {
                continue;
            };
            let (yw, tl) = closed_form_aim(base, &axis, &corridor);
            let q = tip.coords + s0 * dir;
            out.push(aimed(&scene.platform, Origin::Bent { angles_deg }, yw, tl, |yw, tl| {
                translation_onto(base, yw, tl, &q, &pre)
            }));
        }
    }
    out
}
