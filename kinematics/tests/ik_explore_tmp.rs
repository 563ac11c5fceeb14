use kinematics::forward;
use kinematics::inverse::*;
use std::path::Path;

fn load(name: &str) -> kinematics::Robot {
    kinematics::load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots").join(name)).unwrap()
}
struct Rng(u64);
impl Rng { fn next(&mut self) -> f64 { self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15); let mut z = self.0; z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9); z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB); z ^= z >> 31; (z >> 11) as f64 / (1u64 << 53) as f64 } }

#[test]
#[ignore]
fn explore() {
    for (name, frame) in [("cruciform.yaml", IkFrame::Tool), ("series-unit.yaml", IkFrame::Tip)] {
        let robot = load(name);
        for axis in [false, true] {
            let mut rng = Rng(7);
            let n = 5000;
            let mut fails = 0;
            let t0 = std::time::Instant::now();
            let mut hist = std::collections::BTreeMap::new();
            let mut times = vec![];
            for _ in 0..n {
                let q: Vec<f64> = robot.sections().iter().map(|s| (2.0 * rng.next() - 1.0) * s.limit).collect();
                let f = match frame { IkFrame::Tool => forward::base_from_tool(&robot, &q).unwrap(), IkFrame::Tip => forward::base_from_tip(&robot, &q) };
                let mut t = IkTarget::position(f.translation.vector, frame);
                if axis { t = t.with_axis(forward::z_axis(&f), 5f64.to_radians()); }
                let t1 = std::time::Instant::now();
                let r1 = solve(&robot, &t, &IkOptions::default());
                times.push(t1.elapsed().as_nanos() as u64);
                if r1.is_err() { println!("solve failed"); }
                match solve_all(&robot, &t, &IkOptions { starts: 24, ..Default::default() }) {
                    Ok(v) => { *hist.entry(v.len()).or_insert(0) += 1; }
                    Err(e) => { fails += 1; if fails < 5 { println!("{name} axis={axis} q={q:?} {e}"); } }
                }
            }
            times.sort();
            println!("solve median {} ns p90 {} p99 {} max {}", times[n/2], times[n*9/10], times[n*99/100], times[n-1]);
            println!("{name} axis={axis}: fails {fails}/{n}, {:?}/solve_all  hist {:?}", t0.elapsed() / n as u32, hist);
        }
    }
}
