//! Forward kinematics and determinants against closed forms derived independently of this
//! code: the paper's Eq. 15 (checked symbolically in the ERRATA), Craig's PUMA 560 equations
//! (Introduction to Robotics, Eq. 3.14), and the shared reference vectors.

use kinematics::Kinematics;
use kinematics_tests::{random_q, rng};

#[test]
fn eq15_cartesian_duj_determinant_is_4_c5_c6_squared() {
    let robot = robots::find("cartesian-duj").unwrap();
    let interpreted = robot.interpreted();
    for t5 in (-85..=85).step_by(5) {
        for t6 in (-85..=85).step_by(5) {
            let (t5, t6) = (f64::from(t5).to_radians(), f64::from(t6).to_radians());
            let q = [0.3, -0.2, 0.5, 0.7, t5, t6];
            let expected = 4.0 * t5.cos() * t6.cos().powi(2);
            for r in [robot.generated, &interpreted as &dyn Kinematics] {
                let det = r.det(&q).unwrap();
                assert!(
                    (det - expected).abs() < 1e-12,
                    "det {det} vs 4 c5 c6^2 = {expected}"
                );
            }
        }
    }
}

#[test]
fn puma560_matches_craig_closed_form() {
    let (a2, a3, d3, d4) = (0.4318, 0.02032, 0.14909, 0.43307);
    let robot = robots::find("puma560").unwrap();
    let interpreted = robot.interpreted();
    let mut rng = rng(3);
    for _ in 0..500 {
        let q = random_q(robot.generated.model(), &mut rng);
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        let (s4, c4) = q[3].sin_cos();
        let (s5, c5) = q[4].sin_cos();
        let reach = a2 * c2 + a3 * c23 - d4 * s23;
        let p = [
            c1 * reach - d3 * s1,
            s1 * reach + d3 * c1,
            -a3 * s23 - a2 * s2 - d4 * c23,
        ];
        let approach = [
            -c1 * (c23 * c4 * s5 + s23 * c5) - s1 * s4 * s5,
            -s1 * (c23 * c4 * s5 + s23 * c5) + c1 * s4 * s5,
            s23 * c4 * s5 - c23 * c5,
        ];
        for r in [robot.generated, &interpreted as &dyn Kinematics] {
            let t = r.fk(&q).unwrap();
            for i in 0..3 {
                assert!((t[(i, 3)] - p[i]).abs() < 1e-12, "p[{i}] at {q:?}");
                assert!(
                    (t[(i, 2)] - approach[i]).abs() < 1e-12,
                    "r{}3 at {q:?}",
                    i + 1
                );
            }
        }
    }
}

#[test]
fn puma560_home_pose() {
    let t = robots::Puma560.fk(&[0.0; 6]).unwrap();
    let p = [0.45212, 0.14909, -0.43307];
    let r = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
    for i in 0..3 {
        assert!((t[(i, 3)] - p[i]).abs() < 1e-12);
        for j in 0..3 {
            assert!((t[(i, j)] - r[i][j]).abs() < 1e-12);
        }
    }
}

fn reference() -> serde_json::Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/paper-robots.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn generated_code_matches_shared_reference_vectors() {
    let data = reference();
    for (key, name) in [
        ("cartesian", "cartesian-duj"),
        ("cyl1", "cylindrical1-duj"),
        ("cyl2", "cylindrical2-duj"),
        ("spherical", "spherical-duj"),
        ("articulated", "articulated-duj"),
    ] {
        let robot = robots::find(name).unwrap().generated;
        let samples = data["manipulators"][key]["fk_jacobian_samples"]
            .as_array()
            .unwrap();
        assert!(samples.len() >= 10);
        for s in samples {
            let q: Vec<f64> = s["q"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            let t = robot.fk(&q).unwrap();
            let j = robot.jacobian(&q).unwrap();
            for r in 0..4 {
                for c in 0..4 {
                    assert!(
                        (t[(r, c)] - s["T_B_H"][r][c].as_f64().unwrap()).abs() < 1e-9,
                        "{name} T"
                    );
                }
            }
            for r in 0..6 {
                for c in 0..6 {
                    assert!(
                        (j[(r, c)] - s["J"][r][c].as_f64().unwrap()).abs() < 1e-9,
                        "{name} J"
                    );
                }
            }
            let det = s["det_J"].as_f64().unwrap();
            assert!(
                (robot.det(&q).unwrap() - det).abs() < 1e-9 * (1.0 + det.abs()),
                "{name} det"
            );
        }
    }
}
