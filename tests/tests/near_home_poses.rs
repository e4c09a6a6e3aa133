//! Poses at and next to home-like configurations (every revolute joint at 0 or ±90°, each then
//! moved by at most 0, 1e-12, 1e-9 or 1e-7 rad; prismatic joints at 0.5 m moved outward by at
//! most as much) on every built-in six-joint robot, through the driver: a pose that is the FK
//! of a joint vector is never answered unreachable, every solution closes FK to 1e-9, and a
//! certified answer holds the generating configuration wherever it is regular (`|det J| >
//! 1e-6`, no continuum flagged). These are the poses a user tries first and the ones where
//! solutions merge: before this test, the UR and Techman arms 1e-9 to 1e-7 rad from their
//! zero pose were answered "unreachable … complete for this structure" (their closed form's
//! tangent candidates met a singular Jacobian in the polish); the articulated DUJ arm's
//! stretched poses have their own neighbourhood test
//! (`kinematics/tests/ik_complete.rs`, `poses_next_to_home_poses_keep_their_solutions`).

use std::f64::consts::{FRAC_PI_2, PI};

use kinematics::ik::IkError;
use kinematics::ik::limits::Representatives;
use kinematics::ik::solver::{self, SolveOptions};
use kinematics::model::JointKind;
use kinematics_tests::wrapped_distance;
use rand::Rng;

#[test]
fn home_like_poses_and_their_neighbours_keep_their_solutions() {
    let opts = SolveOptions {
        representatives: Representatives::OnePerTurn,
        ..SolveOptions::default()
    };
    let bases: [[f64; 6]; 8] = [
        [0.0; 6],
        [0.0, FRAC_PI_2, 0.0, 0.0, 0.0, 0.0],
        [0.0, -FRAC_PI_2, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, FRAC_PI_2, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, FRAC_PI_2, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, FRAC_PI_2],
        [0.0, 0.0, -FRAC_PI_2, 0.0, FRAC_PI_2, 0.0],
        [0.0, 0.0, PI, 0.0, 0.0, 0.0],
    ];
    let mut checked = 0;
    for builtin in robots::BUILTIN {
        let robot = builtin.generated;
        if robot.dof() != 6 {
            continue;
        }
        let mut rng = kinematics_tests::rng(0x40e ^ builtin.name.len() as u64);
        for base in &bases {
            for delta in [0.0, 1e-12, 1e-9, 1e-7] {
                for _ in 0..2 {
                    let q: Vec<f64> = (0..6)
                        .map(|k| {
                            let d: f64 = delta * rng.random_range(-1.0..1.0);
                            match robot.model().joints[k].kind {
                                JointKind::Revolute => base[k] + d,
                                JointKind::Prismatic => 0.5 + d.abs(),
                            }
                        })
                        .collect();
                    let pose = robot.fk_unchecked(&q);
                    checked += 1;
                    let (sols, complete) =
                        match solver::solve_all_with_completeness(robot, &pose, &opts) {
                            Ok(answer) => answer,
                            // A pose reached by a continuum (the DUJ complete solver's answer).
                            Err(IkError::Singular(_)) => continue,
                            Err(e) => panic!("{}: q = {q:?}: {e}", builtin.name),
                        };
                    assert!(!sols.is_empty(), "{}: q = {q:?}", builtin.name);
                    for s in &sols {
                        assert!(
                            s.position_error <= 1e-9 && s.orientation_error <= 1e-9,
                            "{}: q = {q:?}: {s:?}",
                            builtin.name
                        );
                    }
                    let regular = robot.det_unchecked(&q).abs() > 1e-6
                        && sols.iter().all(|s| s.continuum.is_none());
                    if complete.certified && regular {
                        assert!(
                            sols.iter().any(|s| wrapped_distance(&s.joints, &q) < 1e-4),
                            "{}: q = {q:?}: certified without the generating configuration",
                            builtin.name
                        );
                    }
                }
            }
        }
    }
    assert!(checked > 1000, "{checked} poses");
}
