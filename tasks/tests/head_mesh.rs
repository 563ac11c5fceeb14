//! Scanned heads (issue 15): the clinic's parametric head triangulated
//! (`HeadModel::triangulate`, marching tetrahedra) stands in for a scan; its solids
//! (`HeadModel::mesh_solids`) are measured against the parametric head it was made from, and the
//! loader's checks of `head.mesh` are exercised on it.

mod support;

use nalgebra::Point3;
use planner::collision::SceneCollision;
use planner::geometry::{Rig, Shape, Solid};
use planner::scene::head_mesh::{write_obj, Triangulated};
use planner::scene::{parse_scene, HeadModel, Scene};
use planner::World;
use support::{clinic, planned_clinic, repo_root, temp_dir};

fn triangulated(scene: &Scene, spacing: f64) -> Triangulated {
    HeadModel::triangulate(&scene.head.params, scene.swab.tip_radius + scene.margin, spacing).expect("triangulate")
}

/// `scene` with its head's solids replaced by those of `mesh` (not grown).
fn meshed(scene: &Scene, t: &Triangulated) -> Scene {
    let mut s = scene.clone();
    s.solids.retain(|s| s.rig != Rig::Head);
    s.solids.extend(scene.head.mesh_solids(&t.mesh, 0.0).expect("mesh solids"));
    s
}

#[test]
fn the_triangulated_head_is_a_closed_solid_whose_error_shrinks_with_the_grid() {
    let scene = clinic();
    let (coarse, fine) = (triangulated(&scene, 16.0), triangulated(&scene, 8.0));
    for t in [&coarse, &fine] {
        t.mesh.check_closed().expect("every edge in two triangles");
        // The collision world's own check: closed, consistently oriented, enclosing a volume.
        let shape = Shape::TriMesh { vertices: t.mesh.vertices.clone(), triangles: t.mesh.triangles.clone() };
        World::new(&[Solid::fixed("head", "head", nalgebra::Isometry3::identity(), shape)]).expect("a solid");
        assert!(t.error_mm > 0.0 && t.excess_mm > 0.0 && t.samples > t.mesh.triangles.len());
    }
    // Half the spacing: about four times the triangles and a smaller error.
    let ratio = fine.mesh.triangles.len() as f64 / coarse.mesh.triangles.len() as f64;
    assert!((3.0..5.5).contains(&ratio), "{ratio}");
    assert!(fine.error_mm < coarse.error_mm, "{} vs {}", fine.error_mm, coarse.error_mm);
}

/// The tool and the held swab's distance to the head along the whole clinic procedure, on the
/// mesh and on the parametric head: a body's distance to two solids, each within `e` of the
/// other (the true solid within `error_mm` of the mesh, the mesh within `excess_mm` of it),
/// differ by at most `e` wherever they are farther than `e`.
#[test]
fn a_mesh_head_measures_as_the_parametric_head_within_its_error() {
    let (planner, procedure) = planned_clinic();
    let scene = planner.scene();
    let t = triangulated(scene, 6.0);
    let mesh = SceneCollision::new(&meshed(scene, &t)).expect("mesh world");
    let e = t.error_mm.max(t.excess_mm);
    let (mut compared, mut near) = (0, 0);
    for row in procedure.schedule.rows.iter().step_by(10) {
        let at = |c: &SceneCollision| {
            let m = &c.model;
            let state = m.state(&row.angles, row.stage.unwrap_or(0.0)).expect("state");
            m.tool_distance_to(&state, Some(&c.swab), Rig::Head, f64::NEG_INFINITY, 1e9)
        };
        let (truth, on_mesh) = (at(planner.collision()), at(&mesh));
        if truth > e {
            assert!((on_mesh - truth).abs() <= e + 1e-3, "at {} s: {on_mesh} on the mesh, {truth} (error {e})", row.t);
            compared += 1;
            near += usize::from(truth < 30.0);
        }
    }
    assert!(compared > 300 && near > 50, "{compared} rows compared, {near} within 30 mm of the head");
}

/// The closest point of triangle `abc` to `p` (Ericson's regions), for a distance worked apart
/// from parry.
fn closest_on_triangle(p: Point3<f64>, a: Point3<f64>, b: Point3<f64>, c: Point3<f64>) -> Point3<f64> {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Each sampling target (a point on the parametric tonsil or wall) is nearest to a triangle
/// labelled with its own region: the labels follow the parametric regions.
#[test]
fn each_sampling_target_is_nearest_to_its_own_region() {
    let scene = clinic();
    let t = triangulated(&scene, 6.0);
    let solids = scene.head.mesh_solids(&t.mesh, 0.0).expect("mesh solids");
    for target in scene.head.landmarks.targets() {
        let mut best = (f64::INFINITY, String::new());
        for s in &solids {
            let Shape::MeshRegion { mesh, part, .. } = &s.shape else { continue };
            for &i in part {
                let [a, b, c] = mesh.triangles[i as usize].map(|v| s.world_from_shape * mesh.vertices[v as usize]);
                let d = (closest_on_triangle(target.point, a, b, c) - target.point).norm();
                if d < best.0 {
                    best = (d, s.group.clone());
                }
            }
        }
        assert_eq!(best.1, target.region, "{} mm from the nearest triangle", best.0);
        let interior = solids.iter().filter(|s| matches!(s.shape, Shape::MeshInterior { .. })).count();
        assert_eq!(interior, 1);
    }
}

/// The clinic scene's text with `extra` lines added to its `head` block.
fn clinic_with_head(extra: &str) -> Result<Scene, String> {
    let path = repo_root().join("scenes/clinic.yaml");
    let text = std::fs::read_to_string(&path).expect("clinic.yaml");
    let text = text.replacen("  pitch_deg: 10\n", &format!("  pitch_deg: 10\n{extra}"), 1);
    parse_scene(&text, &path).map_err(|e| e.to_string())
}

#[test]
fn the_loader_refuses_a_mesh_the_corridor_does_not_fit_or_without_its_error() {
    let scene = clinic();
    let t = triangulated(&scene, 12.0);
    let dir = temp_dir("head-mesh");
    let file = dir.join("head.obj");
    write_obj(&t.mesh, std::io::BufWriter::new(std::fs::File::create(&file).expect("obj"))).expect("write");
    let mesh_line = format!("  mesh: {}\n", file.display());
    // A coarse mesh with its error (about 10 mm) leaves the corridor no room: refused at the
    // value of `mesh`, with the numbers.
    let err = clinic_with_head(&format!("{mesh_line}  mesh_error_mm: {}\n", t.error_mm)).expect_err("refused");
    assert!(err.contains("head.mesh: the corridor does not fit the mesh"), "{err}");
    assert!(err.contains("clinic.yaml:60:9: head.mesh:"), "at the value of `mesh`: {err}");
    // A mesh without its error, and an error without a mesh.
    let err = clinic_with_head(&mesh_line).expect_err("refused");
    assert!(err.contains("head.mesh_error_mm") && err.contains("a head mesh needs its error"), "{err}");
    let err = clinic_with_head("  mesh_error_mm: 0.5\n").expect_err("refused");
    assert!(err.contains("head.mesh_error_mm"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A whole procedure planned on a scanned head keeps the margin from the true head. The truth:
/// the clinic scene's own head (its tonsils wiped with their pillars, the insertion 4 mm beyond
/// the margin short of the wall: until then only a head with its arches 32 mm apart planned on
/// the mesh); the scan: that head triangulated on a 1.5 mm grid (about 1M triangles, error
/// about 1.3 mm), loaded as `head.mesh` with its error. Every row of the plan, with its phase's
/// rules, is measured against the parametric head: each pair that must keep the margin keeps it
/// (the regions were grown by the error), and a planned press is at most the error deeper than
/// on the mesh (presses are not grown: the force limit bounds them). Slow unless optimised:
/// `cargo test --release -p swabplan-tasks --test head_mesh -- --ignored` (about 25 s).
#[test]
#[ignore]
fn a_procedure_planned_on_a_scanned_head_keeps_the_margin_from_the_true_head() {
    let truth = clinic_with_head("").expect("the clinic head loads");
    let t = triangulated(&truth, 1.5);
    let dir = temp_dir("scanned-head");
    let file = dir.join("head.obj");
    write_obj(&t.mesh, std::io::BufWriter::new(std::fs::File::create(&file).expect("obj"))).expect("write");
    let scanned =
        clinic_with_head(&format!("  mesh: {}\n  mesh_error_mm: {}\n", file.display(), t.error_mm)).expect("loads");
    std::fs::remove_dir_all(&dir).ok();
    let planner = tasks::Planner::from_scene(scanned).expect("planner");
    let procedure = planner.plan(&tasks::SequenceOptions::default()).unwrap_or_else(|f| panic!("{}", f.error));
    let truth = tasks::Planner::from_scene(truth).expect("truth");
    let model = &truth.collision().model;
    let margin = truth.scene().margin;
    let (mut least, mut deepest, mut rows) = (f64::INFINITY, f64::INFINITY, 0);
    for row in &procedure.schedule.rows {
        let phase = procedure.phase_at(row.t).expect("a phase");
        let (holding, rules) = &procedure.phases[&phase];
        let rules = model.allowed_contacts(rules.margin(), rules.entries().to_vec()).expect("the same groups");
        let state = model.state(&row.angles, row.stage.unwrap_or(0.0)).expect("state");
        let c = model.clearance(&state, holding.part(truth.collision()), &rules);
        assert!(c.distance >= margin - 1e-3, "at {} s: {} mm ({:?}) from the true head", row.t, c.distance, c.closest);
        least = least.min(c.distance);
        deepest = deepest.min(c.allowed_slack);
        rows += 1;
    }
    assert!(deepest >= -t.error_mm - 1e-3, "a press {} mm beyond its allowance on the true head", -deepest);
    eprintln!(
        "{rows} rows: least clearance {least:.3} mm, least allowed slack {deepest:.3} mm, mesh error {}",
        t.error_mm
    );
}

/// The pruned clearance against a mesh head (the best-first search over regions, their trees
/// cut off at the best so far, the boxes' and the regions' bounds) equals the least over every
/// capsule and every triangle, each pair measured by parry's GJK, with the mesh's rules: a
/// capsule axis that reaches a triangle or starts inside is in as deep as anything can be
/// (the coarse 12 mm mesh fills the mouth, so the in-mouth rows are in).
#[test]
fn the_pruned_mesh_clearance_equals_every_triangle_measured() {
    use parry3d::math::{Pose, Vector};
    use parry3d::query::PointQuery;
    let (planner, procedure) = planned_clinic();
    let scene = planner.scene();
    let t = triangulated(scene, 12.0);
    let mut only_head = scene.clone();
    only_head.solids = scene.head.mesh_solids(&t.mesh, 0.5).expect("mesh solids");
    let mesh = SceneCollision::new(&only_head).expect("mesh world");
    let model = &mesh.model;
    let none = model.allowed_contacts(scene.margin, vec![]).expect("rules");
    let v = |p: &Point3<f64>| Vector::new(p.x as f32, p.y as f32, p.z as f32);
    let w = only_head.solids[0].world_from_shape;
    let verts: Vec<Vector> = t.mesh.vertices.iter().map(|p| v(&(w * p))).collect();
    let mut closed = parry3d::shape::TriMesh::new(verts.clone(), t.mesh.triangles.clone()).expect("mesh");
    closed.set_flags(parry3d::shape::TriMeshFlags::ORIENTED).expect("oriented");
    let (lo, hi) =
        verts.iter().fold((Vector::splat(f32::MAX), Vector::splat(f32::MIN)), |(l, h), p| (l.min(*p), h.max(*p)));
    let depth = 0.5 * (hi - lo).length();
    let rows: Vec<_> = procedure.schedule.rows.iter().step_by(60).collect();
    let (mut near, mut inside) = (0, 0);
    for row in &rows {
        let state = model.state(&row.angles, row.stage.unwrap_or(0.0)).expect("state");
        let c = model.clearance(&state, Some(&mesh.swab), &none);
        let mut least = f32::INFINITY;
        for cap in model.capsules(&state, Some(&mesh.swab)) {
            let (a, b, r) = (v(&cap.a), v(&cap.b), cap.radius as f32 + 0.5);
            let seg = parry3d::shape::Segment::new(a, b);
            let d = t
                .mesh
                .triangles
                .iter()
                .map(|tri| {
                    let tri = parry3d::shape::Triangle::new(
                        verts[tri[0] as usize],
                        verts[tri[1] as usize],
                        verts[tri[2] as usize],
                    );
                    parry3d::query::distance(&Pose::IDENTITY, &seg, &Pose::IDENTITY, &tri).expect("supported").distance
                })
                .fold(f32::INFINITY, f32::min);
            let inside = closed.contains_local_point(a);
            least = least.min(if d <= 0.0 || inside { -(r + depth) } else { d - r });
        }
        let got = c.obstacle_distance as f32;
        if least > 0.0 {
            assert!(
                (got - least).abs() <= 1e-3 * (1.0 + least),
                "at {} s: {got} pruned, {least} over every triangle",
                row.t
            );
        } else {
            // In: the search stops at the first pair found in (which of them reports the
            // deepest sentinel does not matter; the state collides).
            assert!(got <= 0.0 && c.collision, "at {} s: {got} pruned, in by every triangle", row.t);
            inside += 1;
        }
        near += usize::from(least > 0.0 && least < 20.0);
    }
    assert!(rows.len() > 60 && near > 5 && inside > 5, "{} rows, {near} within 20 mm, {inside} in", rows.len());
}
