//! The scene loader never panics, whatever the bytes: random text and random edits of the
//! clinic scene give a scene or a `FileError`.

mod support;

use proptest::prelude::*;
use support::clinic_path;

fn clinic_text() -> String {
    std::fs::read_to_string(clinic_path()).expect("clinic.yaml")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(text in "\\PC{0,400}") {
        let _ = planner::scene::parse_scene(&text, &clinic_path());
    }

    #[test]
    fn random_yaml_like_text_never_panics(text in "([a-z_]{1,8}: (\\[[-0-9., ]{0,12}\\]|[-0-9.e]{1,6}|\\{ ?\\}|~|[a-z/.]{1,10})\n( {2}[a-z_]{1,8}: [-0-9a-z.]{0,6}\n){0,3}){0,12}") {
        let _ = planner::scene::parse_scene(&text, &clinic_path());
    }

    #[test]
    fn mutated_clinic_never_panics(
        edits in proptest::collection::vec((0usize..10_000, 0usize..4, "[-0-9a-z:\\[\\]{}, .\n#&*!|>]{0,4}"), 1..6)
    ) {
        let mut text = clinic_text().into_bytes();
        for (at, op, s) in edits {
            let i = at % (text.len() + 1);
            match op {
                0 => { text.splice(i..i, s.bytes()); }
                1 => { let j = (i + s.len().max(1)).min(text.len()); text.drain(i..j); }
                2 => { let j = (i + s.len()).min(text.len()); text.splice(i..j, s.bytes()); }
                _ => {
                    // Swap a number for an extreme one.
                    let j = (i + 1).min(text.len());
                    text.splice(i..j, b"1e308".iter().copied());
                }
            }
        }
        let text = String::from_utf8_lossy(&text);
        let _ = planner::scene::parse_scene(&text, &clinic_path());
    }
}
