//! The workspace point cloud as CSV (`swabplan workspace --points`).

use std::io::Write;
use std::path::Path;

use anyhow::{bail, Context, Result};
use kinematics::WorkspacePoint;

/// Writes the points as CSV: header `x,y,z,alpha1,...,alphaN` (mm, rad), one row per point, each
/// number in Rust's shortest round-trip form so that reading it back gives the same f64. Written
/// whole or not at all (`files::atomic`).
pub fn write_points_csv(path: &Path, points: &[WorkspacePoint]) -> Result<()> {
    let n = points.first().map_or(0, |p| p.angles.len());
    if let Some((index, p)) = points.iter().enumerate().find(|(_, p)| p.angles.len() != n) {
        bail!("point {} has {} angles, the first point has {n}", index + 1, p.angles.len());
    }
    let write = || -> std::io::Result<()> {
        let mut w = files::TempFile::create(path)?;
        write!(w, "x,y,z")?;
        for i in 1..=n {
            write!(w, ",alpha{i}")?;
        }
        writeln!(w)?;
        for p in points {
            write!(w, "{},{},{}", p.position.x, p.position.y, p.position.z)?;
            for a in &p.angles {
                write!(w, ",{a}")?;
            }
            writeln!(w)?;
        }
        w.commit()
    };
    write().with_context(|| format!("cannot write {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::super::tests::{names_in, scratch_dir, series_unit};
    use super::*;
    use kinematics::workspace::{sample_points, tip_bounds};
    use nalgebra::Point3;

    #[test]
    fn point_cloud_csv_round_trips() {
        let robot = series_unit();
        let points = sample_points(&robot, 9).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(points.len(), 81);
        let dir = scratch_dir("csv");
        let path = dir.join("series-unit.csv");
        write_points_csv(&path, &points).unwrap_or_else(|e| panic!("{e}"));
        // Only the final file: the temporary one was renamed.
        assert_eq!(names_in(&dir), ["series-unit.csv"]);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{e}"));
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("x,y,z,alpha1,alpha2"));
        let rows: Vec<Vec<f64>> =
            lines.map(|l| l.split(',').map(|v| v.parse().unwrap_or_else(|e| panic!("{v}: {e}"))).collect()).collect();
        assert_eq!(rows.len(), points.len());
        for (row, p) in rows.iter().zip(&points) {
            assert_eq!(row[..3], [p.position.x, p.position.y, p.position.z]);
            assert_eq!(row[3..], p.angles[..]);
        }
        // The grid includes the limits, so it holds the paper's x extreme (85°, 0).
        let x_max = points.iter().map(|p| p.position.x).fold(f64::NEG_INFINITY, f64::max);
        assert!((x_max - tip_bounds(&robot).x[1]).abs() < 1e-12);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn failed_writes_leave_nothing_behind_and_say_why() {
        let robot = series_unit();
        let points = sample_points(&robot, 3).unwrap_or_else(|e| panic!("{e}"));
        let dir = scratch_dir("fail");
        let missing = dir.join("no-such-dir").join("points.csv");
        let err = write_points_csv(&missing, &points).expect_err("the directory does not exist");
        assert!(format!("{err:#}").contains("cannot write") && err.to_string().contains("points.csv"), "{err:#}");
        assert!(names_in(&dir).is_empty());

        // Mixed angle counts are refused before anything is written.
        let mut mixed = points.clone();
        mixed.push(WorkspacePoint { position: Point3::origin(), angles: vec![0.0] });
        let err = write_points_csv(&dir.join("mixed.csv"), &mixed).expect_err("mixed");
        assert_eq!(err.to_string(), "point 10 has 1 angles, the first point has 2");
        assert!(names_in(&dir).is_empty());

        // An existing file is replaced whole.
        let path = dir.join("points.csv");
        std::fs::write(&path, "old").unwrap_or_else(|e| panic!("{e}"));
        write_points_csv(&path, &points).unwrap_or_else(|e| panic!("{e}"));
        assert!(std::fs::read_to_string(&path).unwrap_or_default().starts_with("x,y,z,alpha1,alpha2\n"));
        assert_eq!(names_in(&dir), ["points.csv"]);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
