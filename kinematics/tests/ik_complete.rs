//! Completeness of `ik::complete` against independent data and an independent solver.

use kinematics::ik::complete;
use kinematics::nalgebra::Matrix4;
use kinematics::{DhRobot, Kinematics};

fn robot(name: &str) -> DhRobot {
    let path = format!("{}/../robots/toml/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    DhRobot::from_path(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{e}"))
}

fn reference() -> serde_json::Value {
    let path = format!(
        "{}/../tests/data/paper-robots.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

const PAPER_ROBOTS: [(&str, &str); 5] = [
    ("cartesian", "cartesian-duj"),
    ("cyl1", "cylindrical1-duj"),
    ("cyl2", "cylindrical2-duj"),
    ("spherical", "spherical-duj"),
    ("articulated", "articulated-duj"),
];

fn wrapped_distance(robot: &dyn Kinematics, a: &[f64], b: &[f64]) -> f64 {
    kinematics::ik::numeric::joint_distance(robot, a, b)
}

#[test]
fn reference_ik_cases_are_matched_exactly() {
    let data = reference();
    for (key, name) in PAPER_ROBOTS {
        let r = robot(name);
        for case in data["manipulators"][key]["ik_cases"].as_array().unwrap() {
            let t = &case["T_B_H"];
            let mut pose = Matrix4::zeros();
            for i in 0..4 {
                for j in 0..4 {
                    pose[(i, j)] = t[i][j].as_f64().unwrap();
                }
            }
            let t0 = std::time::Instant::now();
            let res = complete::solve_all_detailed(&r, &pose).unwrap();
            let el = t0.elapsed();
            let expected: Vec<Vec<f64>> = case["solutions"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| {
                    s["q"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap())
                        .collect()
                })
                .collect();
            eprintln!(
                "{name}: expected {} got {} ({:?}, certified {}, boxes {}, unresolved {}) {:?}",
                expected.len(),
                res.solutions.len(),
                res.reduction,
                res.certified,
                res.boxes,
                res.unresolved_boxes,
                el
            );
            for e in &expected {
                assert!(
                    res.solutions
                        .iter()
                        .any(|s| wrapped_distance(&r, &s.joints, e) < 1e-6),
                    "{name}: missing {e:?}"
                );
            }
            assert_eq!(res.solutions.len(), expected.len(), "{name}");
        }
    }
}
