use std::path::Path;
use kinematics::workspace::*;
fn robot(name: &str) -> kinematics::Robot {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots").join(name);
    kinematics::load_robot(&p).unwrap()
}
#[test]
fn explore() {
    for name in ["series-unit.yaml", "cruciform.yaml"] {
        let r = robot(name);
        let t = std::time::Instant::now();
        let b = tip_bounds(&r);
        println!("{name} {:?}", t.elapsed());
        println!("{:#?}", b);
        if r.tip_from_tool().is_some() {
            let b = tool_bounds(&r).unwrap();
            println!("tool x {:?} y {:?} z {:?} kkt {}", b.x, b.y, b.z, b.kkt_residual);
        }
    }
}
