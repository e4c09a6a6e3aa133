//! The interpreter against independently computed data: `../shared/reference/paper-robots.json`
//! (FK, Jacobian, det of the five paper manipulators) and Craig's PUMA 560 home pose.

mod common;

use common::{PAPER_ROBOTS, reference, robot};
use kinematics::Kinematics;

#[test]
fn puma_home_pose_matches_craig() {
    let puma = robot("puma560");
    let t = puma.fk(&[0.0; 6]).unwrap();
    let expected_p = [0.45212, 0.14909, -0.43307];
    let expected_r = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
    for i in 0..3 {
        assert!(
            (t[(i, 3)] - expected_p[i]).abs() < 1e-12,
            "p[{i}] = {}",
            t[(i, 3)]
        );
        for j in 0..3 {
            assert!((t[(i, j)] - expected_r[i][j]).abs() < 1e-12);
        }
    }
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap()
}

#[test]
fn interpreter_matches_reference_fk_jacobian_det() {
    let data = reference();
    for (key, name) in PAPER_ROBOTS {
        let robot = robot(name);
        let m = &data["manipulators"][key];
        let joints: Vec<&str> = m["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j.as_str().unwrap())
            .collect();
        let ours: Vec<&str> = robot
            .model()
            .joints
            .iter()
            .map(|j| j.name.as_str())
            .collect();
        assert_eq!(joints, ours, "{name}: joint order");
        let samples = m["fk_jacobian_samples"].as_array().unwrap();
        assert!(!samples.is_empty());
        for s in samples {
            let q: Vec<f64> = s["q"].as_array().unwrap().iter().map(f).collect();
            let t = robot.fk(&q).unwrap();
            let j = robot.jacobian(&q).unwrap();
            for r in 0..4 {
                for c in 0..4 {
                    let e = f(&s["T_B_H"][r][c]);
                    assert!(
                        (t[(r, c)] - e).abs() < 1e-9,
                        "{name} T[{r}][{c}] {} vs {e}",
                        t[(r, c)]
                    );
                }
            }
            for r in 0..6 {
                for c in 0..6 {
                    let e = f(&s["J"][r][c]);
                    assert!(
                        (j[(r, c)] - e).abs() < 1e-9,
                        "{name} J[{r}][{c}] {} vs {e} at q={q:?}",
                        j[(r, c)]
                    );
                }
            }
            let det = robot.det(&q).unwrap();
            let e = f(&s["det_J"]);
            assert!(
                (det - e).abs() < 1e-9 * (1.0 + e.abs()),
                "{name} det {det} vs {e}"
            );
        }
    }
}
