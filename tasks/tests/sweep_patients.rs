//! The sweep's patient population against domain.md's table (numbers typed here from the
//! table, not taken from the sampler), the patients' heads in the scene, the scene at another
//! margin, and the summary's grouping.

use nalgebra::{UnitQuaternion, Vector3};
use planner::scene::{load_scene, Scene};
use tasks::sweep::patient::{Patient, Sex, Spread};
use tasks::sweep::run::{Failure, Outcome, Success};
use tasks::sweep::{patients, patients_in, summarise, variant};

const CLINIC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/clinic.yaml");

/// The standard normal's 95th percentile.
const Z95: f64 = 1.6449;
/// Φ(2): the standard normal's distribution function at 2.
const PHI_2: f64 = 0.977_249_868_051_820_8;

/// The standard deviation of a standard normal clamped to ±2, from
/// E[Z²] = (2Φ(2) − 1) − 2·2·φ(2) + 2·2²·(1 − Φ(2)).
fn clipped_sd_factor() -> f64 {
    let density = (-2.0f64).exp() / (2.0 * std::f64::consts::PI).sqrt();
    ((2.0 * PHI_2 - 1.0) - 4.0 * density + 8.0 * (1.0 - PHI_2)).sqrt()
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// (name, men's mean, men's sd, women's mean, women's sd) from domain.md's "Numbers".
fn table() -> [(&'static str, f64, f64, f64, f64); 4] {
    let pct = |p5: f64, p95: f64| (p95 - p5) / (2.0 * Z95);
    [
        // British head length 5/50/95 %iles: men 180/195/205, women 165/180/190 mm.
        ("head_length", 195.0, pct(180.0, 205.0), 180.0, pct(165.0, 190.0)),
        // British head breadth: men 145/155/165, women 135/145/150 mm.
        ("head_breadth", 155.0, pct(145.0, 165.0), 145.0, pct(135.0, 150.0)),
        // Max mouth opening, India (PMC3428458): 51.3 ± 8.3 / 44.3 ± 6.7 mm.
        ("mouth_opening", 51.3, 8.3, 44.3, 6.7),
        // Incisors to posterior pharyngeal wall: 91.2 ± 4.4 / 84.5 ± 3.4 mm.
        ("oral_depth", 91.2, 4.4, 84.5, 3.4),
    ]
}

fn field(p: &Patient, name: &str) -> f64 {
    match name {
        "head_length" => p.head_length,
        "head_breadth" => p.head_breadth,
        "mouth_opening" => p.mouth_opening,
        "oral_depth" => p.oral_depth,
        _ => unreachable!(),
    }
}

#[test]
fn sample_means_and_sds_match_the_table_and_draws_are_clipped_at_two_sd() {
    let n = 20_000;
    let all = patients(11, n);
    let k = clipped_sd_factor();
    assert!((k - 0.9594).abs() < 1e-3, "{k}");
    for (name, m_mean, m_sd, w_mean, w_sd) in table() {
        for (sex, mean, sd) in [(Sex::Man, m_mean, m_sd), (Sex::Woman, w_mean, w_sd)] {
            let v: Vec<f64> = all.iter().filter(|p| p.sex == sex).map(|p| field(p, name)).collect();
            assert_eq!(v.len(), n / 2);
            let (got_mean, got_sd) = mean_sd(&v);
            // Clipping is symmetric: the mean stays; the sd shrinks by the clipped factor.
            let se_mean = k * sd / (v.len() as f64).sqrt();
            let se_sd = sd / (2.0 * v.len() as f64).sqrt();
            assert!((got_mean - mean).abs() < 4.0 * se_mean, "{name} {sex:?}: mean {got_mean} vs {mean}");
            assert!((got_sd - k * sd).abs() < 4.0 * se_sd, "{name} {sex:?}: sd {got_sd} vs {}", k * sd);
            // (1e-3 mm: z95 is typed here to 4 decimals.)
            let (lo, hi) = (mean - 2.0 * sd, mean + 2.0 * sd);
            assert!(v.iter().all(|x| (lo - 1e-3..=hi + 1e-3).contains(x)), "{name} {sex:?} outside [{lo}, {hi}]");
            // Clipped, not redrawn: about 2 × 2.28 % sit on the bounds.
            let at_bounds = v.iter().filter(|x| (**x - lo).abs() < 1e-3 || (**x - hi).abs() < 1e-3).count();
            let expected = 2.0 * (1.0 - PHI_2) * v.len() as f64;
            assert!(
                (at_bounds as f64 - expected).abs() < 5.0 * expected.sqrt(),
                "{name} {sex:?}: {at_bounds} at bounds"
            );
        }
    }
}

#[test]
fn half_men_half_women_exactly_and_pose_within_its_ranges() {
    for n in [1, 2, 7, 1000] {
        let ps = patients(3, n);
        let men = ps.iter().filter(|p| p.sex == Sex::Man).count();
        assert_eq!(men, n.div_ceil(2), "n = {n}");
        assert_eq!(n - men, n / 2);
    }
    let ps = patients(5, 4000);
    let check = |name: &str, v: Vec<f64>, half: f64| {
        assert!(v.iter().all(|x| x.abs() <= half), "{name} beyond ±{half}");
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(*x), b.max(*x)));
        assert!(lo < -0.98 * half && hi > 0.98 * half, "{name} does not span ±{half}: [{lo}, {hi}]");
        // Uniform: mean 0, sd half/√3.
        let (m, sd) = mean_sd(&v);
        let want = half / 3f64.sqrt();
        assert!(m.abs() < 4.0 * want / (v.len() as f64).sqrt(), "{name} mean {m}");
        assert!((sd - want).abs() < 0.03 * want, "{name} sd {sd} vs {want}");
    };
    check("pitch", ps.iter().map(|p| p.delta_pitch_deg).collect(), 15.0);
    check("yaw", ps.iter().map(|p| p.delta_yaw_deg).collect(), 20.0);
    for axis in 0..3 {
        check("position", ps.iter().map(|p| p.offset[axis]).collect(), 10.0);
    }
}

#[test]
fn a_patient_depends_on_seed_and_index_only() {
    let long = patients(9, 50);
    assert_eq!(&long[..10], &patients(9, 10)[..]);
    assert_eq!(long[37], Patient::sample(9, 37));
    assert_ne!(Patient::sample(9, 37).oral_depth, Patient::sample(10, 37).oral_depth);
    assert_ne!(long[2].oral_depth, long[4].oral_depth, "variants draw from different streams");
}

#[test]
fn the_clinic_spread_is_the_default_population_and_the_wide_one_scales_only_the_pose() {
    let clinic = patients(4, 2000);
    assert_eq!(clinic, patients_in(4, 2000, Spread::Clinic));
    let wide = patients_in(4, 2000, Spread::Wide);
    for (c, w) in clinic.iter().zip(&wide) {
        // Same anatomy; the pose's uniform words scaled by the half-ranges over the
        // clinic's (±20° / ±15°, ±30° / ±20°, ±50 mm / ±10 mm).
        assert_eq!(
            (c.head_length, c.head_breadth, c.mouth_opening, c.oral_depth),
            (w.head_length, w.head_breadth, w.mouth_opening, w.oral_depth)
        );
        assert!((w.delta_pitch_deg - c.delta_pitch_deg * 20.0 / 15.0).abs() < 1e-9);
        assert!((w.delta_yaw_deg - c.delta_yaw_deg * 30.0 / 20.0).abs() < 1e-9);
        for k in 0..3 {
            assert!((w.offset[k] - c.offset[k] * 5.0).abs() < 1e-9);
        }
    }
    let span = |v: Vec<f64>, half: f64| {
        assert!(v.iter().all(|x| x.abs() <= half));
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(*x), b.max(*x)));
        assert!(lo < -0.97 * half && hi > 0.97 * half, "[{lo}, {hi}] does not span ±{half}");
    };
    span(wide.iter().map(|p| p.delta_pitch_deg).collect(), 20.0);
    span(wide.iter().map(|p| p.delta_yaw_deg).collect(), 30.0);
    span(wide.iter().map(|p| p.offset[1]).collect(), 50.0);
}

#[test]
fn a_placement_keeps_the_patients_head_where_the_patient_put_it() {
    // A patient's scene re-posed at the nominal placement is the same scene: the head rig's
    // pose is the patient's head pose, not the file's.
    let scene = clinic();
    let mut p = Patient::sample(0, 2);
    p.delta_yaw_deg = 15.0;
    p.offset = [0.0, 30.0, -20.0];
    let v = variant::apply(&scene, &p).expect("a valid head");
    assert_eq!(v.rigs.world_from_head, v.head.world_from_head);
    let mut planner = tasks::Planner::from_scene(v.clone()).expect("planner");
    planner.set_placement(&planner::scene::Placement::NOMINAL).expect("nominal");
    let after = planner.scene();
    assert!((after.head.landmarks.mouth_centre - v.head.landmarks.mouth_centre).norm() < 1e-9);
    for (a, b) in after.solids.iter().zip(&v.solids) {
        assert!(
            (a.world_from_shape.translation.vector - b.world_from_shape.translation.vector).norm() < 1e-9,
            "{}",
            a.name
        );
    }
}

fn clinic() -> Scene {
    load_scene(CLINIC).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_nominal_head_rebuilt_is_the_loaded_one() {
    let scene = clinic();
    let again = variant::with_head(&scene, &scene.head.params).expect("rebuilds");
    assert_eq!(again.solids, scene.solids);
    assert_eq!(again.head.landmarks, scene.head.landmarks);
    assert_eq!(again.head.world_from_head, scene.head.world_from_head);
}

#[test]
fn a_patient_moves_the_head_landmarks_as_the_head_model_documents() {
    let scene = clinic();
    let nominal = &scene.head.params;
    let mut p = Patient::sample(0, 1);
    p.oral_depth = 80.0;
    p.mouth_opening = 38.0;
    p.delta_pitch_deg = -7.0;
    p.delta_yaw_deg = 12.0;
    p.offset = [3.0, -4.0, 5.0];
    let v = variant::apply(&scene, &p).expect("a valid head");
    let h = &v.head;
    assert_eq!(h.params.oral_depth.0, 80.0);
    // The palate shortens with the cavity.
    assert!((h.params.hard_palate.length.0 - nominal.hard_palate.length.0 * 80.0 / 88.0).abs() < 1e-12);
    assert!((h.params.soft_palate.length.0 - nominal.soft_palate.length.0 * 80.0 / 88.0).abs() < 1e-12);
    assert_eq!((h.params.size.length.0, h.params.size.breadth.0), (p.head_length, p.head_breadth));
    // world_from_head = pose · Rz(yaw) · Ry(−pitch), the pose moved by the offset; the
    // clinic's head is pitched 10° and not turned.
    assert_eq!((nominal.pitch_deg.0, nominal.yaw_deg.0), (10.0, 0.0));
    assert_eq!((h.params.pitch_deg.0, h.params.yaw_deg.0), (3.0, 12.0));
    let pose = nominal.pose.to_isometry().expect("pose");
    let want = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 12f64.to_radians())
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -3f64.to_radians());
    assert!((h.world_from_head.rotation.angle_to(&(pose.rotation * want))) < 1e-12);
    let moved = h.landmarks.mouth_centre - scene.head.landmarks.mouth_centre;
    assert!((moved - Vector3::new(3.0, -4.0, 5.0)).norm() < 1e-9, "{moved}");
    // The corridor ends on the posterior wall, lips' thickness + oral depth behind the opening
    // plane along the head's x axis.
    let head_x = h.world_from_head.rotation * Vector3::x();
    let along = -h.landmarks.corridor_direction.dot(&head_x) * h.landmarks.corridor_length;
    assert!((along - (h.params.lips.thickness.0 + 80.0)).abs() < 1e-9, "{along}");
    // The lip edges sit the opening plus one lip thickness apart (each edge's axis half a
    // thickness beyond its incisal edge).
    let centre = |name: &str| {
        v.solids.iter().find(|s| s.name == name).unwrap_or_else(|| panic!("{name}")).world_from_shape.translation.vector
    };
    let gap = (centre("lip_upper/edge") - centre("lip_lower/edge")).norm();
    assert!((gap - (38.0 + h.params.lips.thickness.0)).abs() < 1e-9, "{gap}");
    // Only the head changed: the other solids are the scene's, and as many head solids.
    let others = |s: &Scene| s.solids.iter().filter(|x| !variant::is_head_solid(x)).cloned().collect::<Vec<_>>();
    assert_eq!(others(&v), others(&scene));
    assert_eq!(v.solids.len(), scene.solids.len());
}

#[test]
fn a_head_the_model_refuses_is_a_reason_not_a_panic() {
    let scene = clinic();
    let mut p = Patient::sample(0, 0);
    p.mouth_opening = 20.0; // the uvula would rest on the tongue
    let e = variant::apply(&scene, &p).expect_err("refused").to_string();
    assert!(e.starts_with("head.mouth.height: the gap between the uvula's tip and the tongue"), "{e}");
}

#[test]
fn another_margin_is_the_collision_margin_and_the_loader_says_whether_the_file_would_load() {
    let scene = clinic();
    let at3 = variant::at_margin(&scene, 3.0);
    assert_eq!(at3.margin, 3.0);
    assert_eq!(at3.solids, scene.solids);
    let text = std::fs::read_to_string(CLINIC).expect("scene text");
    assert_eq!(variant::loader_refusal(&scene, &text, 2.0), None);
    assert_eq!(variant::loader_refusal(&scene, &text, 0.5), None);
    // The holder's hole (half-side 4 mm) cannot leave the 1.5 mm swab tip 3 mm.
    let why = variant::loader_refusal(&scene, &text, 3.0).expect("refused at 3 mm");
    assert!(why.starts_with("holder.hole_radius: "), "{why}");
    // The head model's corridor checks take the margin: a 36 mm mouth leaves 13.5 mm under the
    // uvula, too little for the 3 mm swab tip and 5.5 mm either side.
    let mut p = Patient::sample(0, 1);
    p.mouth_opening = 36.0;
    assert!(variant::apply(&scene, &p).is_ok());
    let e = variant::apply(&variant::at_margin(&scene, 5.5), &p).expect_err("too narrow at 5.5 mm").to_string();
    assert!(e.starts_with("head.mouth.height: "), "{e}");
}

fn outcome(variant: usize, margin: f64, result: Result<Success, Failure>) -> Outcome {
    Outcome { variant, sex: Sex::of_variant(variant), margin, result, placement: None, elapsed_s: 0.0 }
}

fn ok(c: f64) -> Result<Success, Failure> {
    Ok(Success { min_clearance: Some(c), closest: Some(["swab_tip".into(), "tongue".into()]), duration_s: 30.0 })
}

fn fail(step: &str, reason: &str) -> Result<Success, Failure> {
    Err(Failure { index: 2, step: step.into(), kind: "not_certified", reason: reason.into() })
}

#[test]
fn the_summary_groups_failures_by_normalised_reason() {
    let outcomes = vec![
        outcome(0, 2.0, ok(2.5)),
        outcome(0, 3.0, fail("insert", "motion 3 of 40: clearance 2.10 mm")),
        outcome(1, 2.0, fail("insert", "motion 7 of 41: clearance 1.90 mm")),
        outcome(1, 3.0, fail("insert", "motion 2 of 40: clearance 2.95 mm")),
        outcome(2, 2.0, ok(3.5)),
        outcome(2, 3.0, fail("insert", "something else")),
        outcome(3, 2.0, fail("insert", "motion 1 of 9: clearance 0.5 mm")),
        outcome(3, 3.0, ok(3.1)),
    ];
    let mut shuffled = outcomes.clone();
    shuffled.reverse();
    let s = summarise(&outcomes, 4, 0, 2.0, &[(3.0, "holder".into())]);
    assert_eq!(s, summarise(&shuffled, 4, 0, 2.0, &[(3.0, "holder".into())]), "order of the outcomes does not matter");
    assert_eq!((s.men, s.women), (2, 2));
    assert_eq!(s.success_rate, 0.5);
    let rates: Vec<(f64, usize, f64)> = s.by_margin.iter().map(|m| (m.margin, m.successes, m.success_rate)).collect();
    assert_eq!(rates, vec![(2.0, 2, 0.5), (3.0, 1, 0.25)]);
    assert_eq!(
        (s.by_margin[0].loader_refusal.as_deref(), s.by_margin[1].loader_refusal.as_deref()),
        (None, Some("holder"))
    );
    let groups: Vec<(f64, &str, usize, usize)> =
        s.failures.iter().map(|f| (f.margin, f.reason.as_str(), f.count, f.example_variant)).collect();
    assert_eq!(
        groups,
        vec![
            (2.0, "motion # of #: clearance # mm", 2, 1),
            (3.0, "motion # of #: clearance # mm", 2, 0),
            (3.0, "something else", 1, 2),
        ]
    );
    assert_eq!(s.failures[0].example, "motion 7 of 41: clearance 1.90 mm");
    let members: Vec<&[usize]> = s.failures.iter().map(|f| f.variants.as_slice()).collect();
    assert_eq!(members, vec![&[1, 3][..], &[0, 1][..], &[2][..]]);
    assert_eq!((s.clearance.stats.count, s.clearance.stats.min, s.clearance.stats.max), (2, Some(2.5), Some(3.5)));
    assert_eq!(s.clearance.stats.mean, Some(3.0));
    assert_eq!(s.clearance.closest[0].count, 2);
    let sexes: Vec<(Sex, usize, usize)> = s.by_sex.iter().map(|x| (x.sex, x.runs, x.successes)).collect();
    assert_eq!(sexes, vec![(Sex::Man, 2, 2), (Sex::Woman, 2, 0)]);
}
