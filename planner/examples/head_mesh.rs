//! Triangulates the parametric head of a scene (marching tetrahedra, `planner::scene::head_mesh`)
//! and writes it as an OBJ, the mesh a scan of that head would give:
//!
//! `cargo run --release -p swabplan-planner --example head_mesh -- SCENE SPACING_MM OUT.obj`
//!
//! Prints the triangle count and the measured error (mm) as JSON; put the error in the scene's
//! `head.mesh_error_mm` beside `head.mesh: OUT.obj`.

use planner::scene::{head_mesh::write_obj, load_scene, HeadModel};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [scene, spacing, out] = args.as_slice() else {
        return Err("usage: head_mesh SCENE SPACING_MM OUT.obj".into());
    };
    let scene = load_scene(std::path::Path::new(scene))?;
    let spacing: f64 = spacing.parse()?;
    let clearance = scene.swab.tip_radius + scene.margin;
    let t = HeadModel::triangulate(&scene.head.params, clearance, spacing)?;
    // Whole or nothing: written beside the target, renamed over it once complete.
    let mut file = files::TempFile::create(out)?;
    write_obj(&t.mesh, &mut file)?;
    file.commit()?;
    println!(
        "{}",
        serde_json::json!({
            "schema_version": 1, "triangles": t.mesh.triangles.len(), "vertices": t.mesh.vertices.len(),
            "error_mm": t.error_mm, "excess_mm": t.excess_mm, "samples": t.samples,
        })
    );
    Ok(())
}
