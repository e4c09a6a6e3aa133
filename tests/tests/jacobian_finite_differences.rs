//! The Jacobian (rows [v; ω] of the last frame's origin, base frame) against central finite
//! differences of forward kinematics, for every built-in robot, generated and interpreted.

use kinematics::Kinematics;
use kinematics::nalgebra::{Matrix3, Matrix4, Vector3};
use kinematics_tests::{random_q, rng};

fn numeric_jacobian(robot: &dyn Kinematics, q: &[f64]) -> Vec<[f64; 6]> {
    let h = 1e-6;
    (0..q.len())
        .map(|i| {
            let mut qp = q.to_vec();
            let mut qm = q.to_vec();
            qp[i] += h;
            qm[i] -= h;
            let tp = robot.fk_unchecked(&qp);
            let tm = robot.fk_unchecked(&qm);
            let t = robot.fk_unchecked(q);
            let dp = (translation(&tp) - translation(&tm)) / (2.0 * h);
            // ω^ = dR/dq Rᵀ.
            let dr = (rotation(&tp) - rotation(&tm)) / (2.0 * h);
            let w = dr * rotation(&t).transpose();
            [dp.x, dp.y, dp.z, w[(2, 1)], w[(0, 2)], w[(1, 0)]]
        })
        .collect()
}

fn translation(t: &Matrix4<f64>) -> Vector3<f64> {
    Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)])
}

fn rotation(t: &Matrix4<f64>) -> Matrix3<f64> {
    t.fixed_view::<3, 3>(0, 0).into_owned()
}

#[test]
fn jacobian_matches_finite_differences() {
    for builtin in robots::BUILTIN {
        let interpreted = builtin.interpreted();
        let robots: [&dyn Kinematics; 2] = [builtin.generated, &interpreted];
        let mut rng = rng(7);
        for _ in 0..50 {
            let q = random_q(builtin.generated.model(), &mut rng);
            for robot in robots {
                let j = robot.jacobian(&q).unwrap();
                let numeric = numeric_jacobian(robot, &q);
                for (c, col) in numeric.iter().enumerate() {
                    for r in 0..6 {
                        assert!(
                            (j[(r, c)] - col[r]).abs() < 1e-6,
                            "{}: J[{r}][{c}] = {} vs finite difference {} at {q:?}",
                            builtin.name,
                            j[(r, c)],
                            col[r]
                        );
                    }
                }
            }
        }
    }
}
