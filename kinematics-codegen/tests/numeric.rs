//! The generator's self-check: the DAG (exactly what the emitted code computes) evaluated
//! numerically against a plain 4×4 matrix product, finite differences and LU.

mod common;

use common::*;
use kinematics_codegen::compile;
use kinematics_schema::model::RobotModel;

fn models() -> Vec<(String, RobotModel)> {
    let mut all = workspace_robots();
    all.push(("exotic-standard".into(), exotic_standard()));
    all.push(("exotic-modified".into(), exotic_modified()));
    all
}

fn assert_pose(name: &str, what: &str, got: &[f64], want: &Mat4, tol: f64) {
    for i in 0..3 {
        for j in 0..4 {
            let (g, w) = (got[4 * i + j], want[i][j]);
            assert!((g - w).abs() <= tol, "{name} {what}[{i}][{j}]: {g} vs {w}");
        }
    }
}

#[test]
fn fk_matches_matrix_product() {
    for (name, model) in models() {
        let c = compile(&model);
        let mut rng = Rng::new(7);
        for _ in 0..200 {
            let q = rng.joints(&model);
            let v = c.dag.eval_all(&q);
            let fk: Vec<f64> = c.fk.iter().map(|id| v[id.index()]).collect();
            assert_pose(&name, "fk", &fk, &reference_fk(&model, &q), 1e-13);
        }
    }
}

#[test]
fn partial_chains_match_and_compose_to_fk() {
    for (name, model) in models() {
        let c = compile(&model);
        let (Some(forearm), Some(wrist)) = (c.forearm, c.wrist) else {
            assert!(model.ik.is_none(), "{name}");
            continue;
        };
        let mut rng = Rng::new(11);
        for _ in 0..200 {
            let q = rng.joints(&model);
            let v = c.dag.eval_all(&q);
            let f: Vec<f64> = forearm.iter().map(|id| v[id.index()]).collect();
            let w: Vec<f64> = wrist.iter().map(|id| v[id.index()]).collect();
            let (rf, rw) = reference_split(&model, &q);
            assert_pose(&name, "forearm", &f, &rf, 1e-13);
            assert_pose(&name, "wrist", &w, &rw, 1e-13);
            assert_pose(
                &name,
                "forearm·wrist",
                &c.fk.map(|id| v[id.index()]),
                &mul(&rf, &rw),
                1e-13,
            );
        }
    }
}

#[test]
fn jacobian_matches_finite_differences() {
    for (name, model) in models() {
        let c = compile(&model);
        let mut rng = Rng::new(3);
        for _ in 0..50 {
            let q = rng.joints(&model);
            let v = c.dag.eval_all(&q);
            let want = numeric_jacobian(&model, &q);
            for (k, (id, w)) in c.jacobian.iter().zip(&want).enumerate() {
                let g = v[id.index()];
                assert!(
                    (g - w).abs() < 1e-7,
                    "{name} J[{}][{}]: {g} vs {w}",
                    k % 6,
                    k / 6
                );
            }
        }
    }
}

#[test]
fn determinant_matches_lu() {
    for (name, model) in models() {
        let c = compile(&model);
        let Some(det) = c.det else {
            assert_ne!(model.dof(), 6, "{name}");
            continue;
        };
        let mut rng = Rng::new(5);
        for _ in 0..200 {
            let q = rng.joints(&model);
            let v = c.dag.eval_all(&q);
            let j: Vec<f64> = c.jacobian.iter().map(|id| v[id.index()]).collect();
            let (g, w) = (v[det.index()], lu_det(6, &j));
            assert!(
                (g - w).abs() <= 1e-12 * (1.0 + w.abs()),
                "{name} det: {g} vs {w}"
            );
        }
    }
}

#[test]
fn cartesian_duj_det_is_eq_15() {
    // ERRATA: det J = 4 c5 c6^2 for joint order (X, Y, Z, theta4, theta5, theta6).
    let (_, model) = workspace_robots()
        .into_iter()
        .find(|(n, _)| n == "cartesian-duj")
        .expect("cartesian-duj.toml");
    let c = compile(&model);
    let det = c.det.expect("6 joints");
    let mut rng = Rng::new(9);
    for _ in 0..500 {
        let q = rng.joints(&model);
        let v = c.dag.eval_all(&q);
        let want = 4.0 * q[4].cos() * q[5].cos().powi(2);
        assert!(
            (v[det.index()] - want).abs() < 1e-13,
            "{} vs {want}",
            v[det.index()]
        );
    }
    // Block-triangular: the arm variables do not reach the determinant at all.
    let reach = c.dag.reachable(&[det]);
    for (k, reached) in reach.iter().enumerate() {
        if *reached {
            let node = c.dag.node(kinematics_codegen::expr::NodeId::from_index(k));
            assert!(
                !matches!(node, kinematics_codegen::expr::Node::Var(_)),
                "{node:?}"
            );
        }
    }
}

#[test]
fn determinant_near_a_coupled_singularity() {
    // ERRATA: an articulated-duj configuration with |det| ~ 3e-16. The expanded polynomial
    // must agree with LU to rounding there (both are O(1e-16) in absolute terms).
    let (_, model) = workspace_robots()
        .into_iter()
        .find(|(n, _)| n == "articulated-duj")
        .expect("articulated-duj.toml");
    let c = compile(&model);
    let q = [0.0, 0.068027, -0.018583, 1.008142, 0.666786, 0.638558];
    let v = c.dag.eval_all(&q);
    let j: Vec<f64> = c.jacobian.iter().map(|id| v[id.index()]).collect();
    let (got, lu) = (v[c.det.expect("6 joints").index()], lu_det(6, &j));
    assert!(got.abs() < 1e-6 && lu.abs() < 1e-6, "{got} {lu}");
    assert!((got - lu).abs() < 1e-14, "{got} vs {lu}");
}
