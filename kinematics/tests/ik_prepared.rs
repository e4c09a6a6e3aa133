//! The prepared offset-wrist solvers (`ik::prepared`) against the unprepared ones on the same
//! poses: the prepared iteration against `iterative::run_branch` (the same fixed-point map, so
//! the same runs converge to the same configurations), the prepared `solve_all` against the
//! driver's `solver::solve_all`, and the prepared `nearest` against the nearest of the
//! complete solver's whole solution set (brute force). The `#[ignore]`d test runs the last
//! two over 1,024 poses (`cargo test --release -p kinematics --test ik_prepared --
//! --ignored`).

mod common;

use std::f64::consts::PI;

use common::{max_diff, robot, uniform_q};
use kinematics::Kinematics;
use kinematics::ik::complete::CompleteSolver;
use kinematics::ik::iterative::{self, BranchOutcome, IterativeOptions};
use kinematics::ik::numeric::SplitMix64;
use kinematics::ik::prepared::{PreparedIteration, PreparedSolver, RunOutcome};
use kinematics::ik::solutions::seed_distance;
use kinematics::ik::wrist::OffsetClass;
use kinematics::ik::{IkError, Solution, solver};
use kinematics::nalgebra::Matrix4;

fn poses(robot: &dyn Kinematics, n: usize, seed: u64) -> Vec<Matrix4<f64>> {
    let mut rng = SplitMix64::new(seed);
    (0..n)
        .map(|_| robot.fk_unchecked(&uniform_q(robot, &mut rng, (0.2, 1.5), (-PI, PI))))
        .collect()
}

/// FK error of `q` against `target` (position metres + orientation as the largest rotation
/// entry difference), computed here.
fn fk_error(robot: &dyn Kinematics, q: &[f64], target: &Matrix4<f64>) -> f64 {
    let t = robot.fk_unchecked(q);
    (t - target).amax()
}

fn same_set(robot: &dyn Kinematics, a: &[Solution], b: &[Solution], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter().all(|x| {
            b.iter()
                .any(|y| max_diff(robot, &x.joints, &y.joints) < tol)
        })
}

#[test]
fn prepared_iteration_follows_the_iterative_method() {
    for name in ["articulated-duj", "cylindrical1-duj", "spherical-duj"] {
        let robot = robot(name);
        let prepared = PreparedIteration::new(&robot).unwrap();
        let pure = IterativeOptions {
            newton_threshold: None,
            warm_start: false,
            ..IterativeOptions::default()
        };
        let arm = kinematics::ik::arm::ArmGeometry::from_robot(&robot).unwrap();
        let wrist = kinematics::ik::wrist::WristGeometry::from_robot(&robot).unwrap();
        let (mut both, mut runs) = (0, 0);
        for pose in poses(&robot, 60, 11) {
            let set = prepared.iterate(&pose, &pure).unwrap();
            assert_eq!(set.runs().len(), 2 * prepared.branch_count());
            for run in set.runs() {
                runs += 1;
                let reference = iterative::run_branch(
                    &robot, &arm, &wrist, &pose, run.branch, run.class, &pure,
                );
                let converged = run.outcome == RunOutcome::Converged;
                // The same map: the same runs converge (a run ending within a couple of
                // iterations of a threshold may differ by round-off, never a converged one
                // far from it).
                if converged != (reference.outcome == BranchOutcome::Converged) {
                    assert!(
                        run.iterations > 20 || reference.iterations() > 20,
                        "{name}: {run:?} vs {:?}",
                        reference.outcome
                    );
                    continue;
                }
                if !converged {
                    continue;
                }
                both += 1;
                assert!(run.cpe < pure.tolerance);
                assert!((run.iterations as i64 - reference.iterations() as i64).abs() <= 1);
                assert_eq!(reference.solutions.len(), 2);
                for q in &run.joints {
                    assert!(fk_error(&robot, q, &pose) < 1e-9, "{name}: {q:?}");
                    assert!(
                        reference
                            .solutions
                            .iter()
                            .any(|s| max_diff(&robot, &s.joints, q) < 1e-8),
                        "{name}: {q:?} not among {:?}",
                        reference.solutions
                    );
                }
            }
        }
        assert!(
            both * 2 > runs,
            "{name}: only {both} of {runs} runs converged"
        );
    }
}

/// `iterative::iterate` (bisector form) runs its fixed-point phase on the prepared lanes and
/// its Newton tail itself; `iterative::iterate_with` on the same arm and wrist runs all of it
/// itself. Their traces must agree: outcomes (with the same failure reasons), iteration and
/// Newton-step counts, CPE sequences to round-off, restarts and solutions.
#[test]
fn iterate_led_by_the_prepared_loop_is_the_free_iteration() {
    let generated = &robots::ArticulatedDuj;
    let interpreted = robot("articulated-duj");
    let pure = IterativeOptions {
        newton_threshold: None,
        ..IterativeOptions::default()
    };
    let (mut compared, mut restarted) = (0, 0);
    for robot in [generated as &dyn Kinematics, &interpreted] {
        let arm = kinematics::ik::arm::ArmGeometry::from_robot(robot).unwrap();
        let wrist = kinematics::ik::wrist::WristGeometry::from_robot(robot).unwrap();
        for opts in [IterativeOptions::default(), pure] {
            for pose in poses(robot, 200, 31) {
                let led = iterative::iterate(robot, &pose, &opts).unwrap();
                let own = iterative::iterate_with(robot, &arm, &wrist, &pose, &opts).unwrap();
                assert_eq!(led.traces.len(), own.traces.len());
                for (a, b) in led.traces.iter().zip(&own.traces) {
                    assert_eq!((a.branch, a.class), (b.branch, b.class));
                    // Round-off may move a run that ends slowly across a threshold; every
                    // other run must be the same run.
                    if a.iterations() > 20 || b.iterations() > 20 {
                        continue;
                    }
                    compared += 1;
                    restarted += usize::from(a.warm_start);
                    assert_eq!(a.outcome, b.outcome, "{pose}");
                    assert_eq!(a.iterations(), b.iterations(), "{:?} vs {:?}", a.cpe, b.cpe);
                    assert_eq!(a.newton_steps, b.newton_steps);
                    assert_eq!(a.warm_start, b.warm_start);
                    for (x, y) in a.cpe.iter().zip(&b.cpe) {
                        assert!(
                            (x - y).abs() < 1e-12 + 1e-8 * y,
                            "{:?} vs {:?}",
                            a.cpe,
                            b.cpe
                        );
                    }
                    assert_eq!(a.solutions.len(), b.solutions.len());
                    for (x, y) in a.solutions.iter().zip(&b.solutions) {
                        assert!(max_diff(robot, &x.joints, &y.joints) < 1e-9);
                    }
                    assert_eq!(a.last_joints.is_some(), b.last_joints.is_some());
                }
            }
        }
    }
    assert!(compared > 5000, "only {compared} runs compared");
    assert!(restarted > 20, "only {restarted} restarted runs compared");
}

/// The runs of one `iterate` call are evaluated together as lanes (eight, then narrower as
/// runs end); each must be exactly the run done alone (`run`, one lane), bit for bit, also
/// when runs end by the iteration cap, stagnation or unreachability.
#[test]
fn runs_evaluated_together_are_the_runs_alone() {
    let robot = &robots::ArticulatedDuj;
    let prepared = PreparedIteration::new(robot).unwrap();
    let capped = IterativeOptions {
        max_iterations: 4,
        ..IterativeOptions::default()
    };
    let strict = IterativeOptions {
        stagnation_ratio: 0.2,
        stagnation_window: 1,
        ..IterativeOptions::default()
    };
    let mut outcomes = std::collections::BTreeSet::new();
    for opts in [IterativeOptions::default(), capped, strict] {
        for pose in poses(robot, 150, 23) {
            let set = prepared.iterate(&pose, &opts).unwrap();
            for run in set.runs() {
                let alone = prepared.run(&pose, run.branch, run.class, &opts).unwrap();
                assert_eq!(*run, alone, "{pose}");
                outcomes.insert(
                    format!("{:?}", run.outcome)
                        .split(' ')
                        .next()
                        .map(String::from),
                );
            }
        }
    }
    // The comparison saw runs ending in each of these ways.
    for o in ["Converged", "Unreachable", "IterationLimit", "Stagnated"] {
        assert!(
            outcomes.contains(&Some(o.to_string())),
            "{o} not seen: {outcomes:?}"
        );
    }
}

#[test]
fn prepared_iteration_works_on_the_generated_robot() {
    let generated = &robots::ArticulatedDuj;
    let interpreted = robot("articulated-duj");
    let a = PreparedIteration::new(generated).unwrap();
    let b = PreparedIteration::new(&interpreted).unwrap();
    let opts = IterativeOptions::default();
    for pose in poses(generated, 40, 5) {
        let (x, y) = (
            a.iterate(&pose, &opts).unwrap(),
            b.iterate(&pose, &opts).unwrap(),
        );
        for (r, s) in x.runs().iter().zip(y.runs()) {
            assert_eq!(r.outcome, s.outcome);
            if r.outcome == RunOutcome::Converged {
                for (p, q) in r.joints.iter().zip(&s.joints) {
                    assert!(max_diff(generated, p, q) < 1e-12);
                }
            }
        }
    }
}

fn check_solver(robot: &dyn Kinematics, targets: &[Matrix4<f64>]) {
    let prepared = PreparedSolver::new(robot).unwrap();
    let complete = CompleteSolver::new(robot).unwrap();
    let mut rng = SplitMix64::new(99);
    let mut fast = 0;
    for pose in targets {
        let driver = solver::solve_all(robot, pose);
        let mine = prepared.solve_all(pose);
        match (&driver, &mine) {
            (Ok(a), Ok(b)) => assert!(
                same_set(robot, a, b, 1e-7),
                "{}: driver {a:?}\nprepared {b:?}",
                robot.name()
            ),
            (Err(a), Err(b)) => assert_eq!(
                std::mem::discriminant(a),
                std::mem::discriminant(b),
                "{a} vs {b}"
            ),
            _ => panic!("driver {driver:?} vs prepared {mine:?}"),
        }
        // Every solution of the complete solver (interval subdivision over every branch),
        // no more.
        let all = complete.solve(pose).unwrap().solutions;
        if let Ok(b) = &mine {
            assert!(
                same_set(robot, &all, b, 1e-7),
                "{}: complete {all:?}\nprepared {b:?}",
                robot.name()
            );
        } else if !matches!(mine, Err(IkError::Singular(_))) {
            assert!(
                all.is_empty(),
                "{mine:?} but the complete solver has {all:?}"
            );
        }
        // The nearest solution, by brute force over the complete solver's set; the third
        // seed is 0.02 rad from a solution (the driver's shortcut case).
        let near = all
            .first()
            .map(|s| s.joints.iter().map(|x| x + 0.02).collect::<Vec<f64>>());
        for seed in [
            vec![0.0; 6],
            uniform_q(robot, &mut rng, (0.2, 1.5), (-PI, PI)),
        ]
        .into_iter()
        .chain(near)
        {
            let best = all
                .iter()
                .map(|s| seed_distance(robot, &s.joints, &seed))
                .fold(f64::INFINITY, f64::min);
            match prepared.nearest(pose, &seed) {
                Ok(s) => {
                    assert!(s.position_error < 1e-9 && s.orientation_error < 1e-9);
                    let d = seed_distance(robot, &s.joints, &seed);
                    assert!(
                        (d - best).abs() < 1e-7,
                        "nearest at {d}, best of the complete set {best}"
                    );
                    if s.method == kinematics::ik::Method::Iterative {
                        fast += 1;
                    }
                }
                Err(e) => assert!(all.is_empty(), "{e} but {} solutions exist", all.len()),
            }
            // The driver: the nearest of every solution too, except that a solution on the
            // seed's own branch within `NEAREST_SHORTCUT` may answer (documented).
            match solver::solve_nearest(robot, pose, &seed) {
                Ok(s) => {
                    assert!(s.position_error < 1e-9 && s.orientation_error < 1e-9);
                    let d = seed_distance(robot, &s.joints, &seed);
                    assert!(
                        (d - best).abs() < 1e-7 || d <= solver::NEAREST_SHORTCUT,
                        "driver nearest at {d}, best of the complete set {best}"
                    );
                }
                Err(e) => assert!(all.is_empty(), "{e} but {} solutions exist", all.len()),
            }
        }
    }
    assert!(fast > 0, "the certified fast path never answered");
}

#[test]
fn prepared_solver_agrees_with_the_driver_and_brute_force_nearest() {
    let interpreted = robot("articulated-duj");
    check_solver(&interpreted, &poses(&interpreted, 40, 3));
    check_solver(&robots::ArticulatedDuj, &poses(&interpreted, 40, 4));
    let cyl = robot("cylindrical1-duj");
    check_solver(&cyl, &poses(&cyl, 30, 8));
}

#[test]
#[ignore = "1,024 poses: run in release"]
fn prepared_solver_agrees_on_1024_poses() {
    let generated = &robots::ArticulatedDuj;
    check_solver(generated, &poses(generated, 1024, 7));
}

#[test]
fn bad_inputs_are_typed_errors() {
    let robot = robot("articulated-duj");
    let prepared = PreparedSolver::new(&robot).unwrap();
    let iteration = prepared.iteration();
    let mut pose = robot.fk_unchecked(&[0.3, 0.4, -0.5, 0.2, 0.1, 0.3]);
    let opts = IterativeOptions::default();
    assert!(matches!(
        prepared.nearest(&pose, &[0.0; 5]),
        Err(IkError::Joints(_))
    ));
    assert!(matches!(
        prepared.nearest(&pose, &[f64::NAN; 6]),
        Err(IkError::Joints(_))
    ));
    assert!(matches!(
        iteration.run(&pose, 4, OffsetClass::Principal, &opts),
        Err(IkError::Unsupported(_))
    ));
    let bad = IterativeOptions {
        tolerance: -1.0,
        ..opts
    };
    assert!(matches!(
        iteration.iterate(&pose, &bad),
        Err(IkError::Unsupported(_))
    ));
    pose[(0, 3)] = f64::NAN;
    assert!(matches!(
        prepared.solve_all(&pose),
        Err(IkError::NonFinitePose { .. })
    ));
    // Far out of reach: a certified "no solution".
    let mut far = Matrix4::identity();
    far[(0, 3)] = 3.0;
    assert!(matches!(
        prepared.solve_all(&far),
        Err(IkError::Unreachable { .. })
    ));
    for run in iteration.iterate(&far, &opts).unwrap().runs() {
        assert_eq!(run.outcome, RunOutcome::Unreachable { iteration: 1 });
    }
    // Robots without an offset DUJ wrist are refused.
    for name in ["puma560", "articulated-duj-zero-offset", "ur5e"] {
        let r = common::robot(name);
        assert!(
            matches!(PreparedIteration::new(&r), Err(IkError::Unsupported(_))),
            "{name}"
        );
    }
}

#[test]
fn base_and_tool_transforms_are_handled() {
    let text = std::fs::read_to_string(common::robot_path("articulated-duj")).unwrap();
    let text = text.replace(
        "[ik]",
        "[base]\nxyz = [0.3, -0.2, 0.5]\nrpy = [10, -20, 30]\n\n[tool]\nxyz = [0.0, 0.05, 0.12]\nrpy = [0, 15, 0]\n\n[ik]",
    );
    let r = kinematics::DhRobot::from_toml(&text, "articulated-duj-base-tool.toml").unwrap();
    assert!(r.model().base.is_some() && r.model().tool.is_some());
    let targets = poses(&r, 30, 21);
    check_solver(&r, &targets);
    // The generating configuration is among the prepared answers.
    let mut rng = SplitMix64::new(21);
    let prepared = PreparedSolver::new(&r).unwrap();
    for _ in 0..10 {
        let q = uniform_q(&r, &mut rng, (0.2, 1.5), (-PI, PI));
        let all = prepared.solve_all(&r.fk_unchecked(&q)).unwrap();
        assert!(all.iter().any(|s| max_diff(&r, &s.joints, &q) < 1e-6));
    }
}

/// Branch following: with the generating configuration (slightly perturbed) as the seed,
/// the seed's branch gives back the generating configuration whenever it is certified, and
/// whatever it returns is one of the complete solver's solutions.
#[test]
fn seed_branch_follows_the_generating_configuration() {
    let generated = &robots::ArticulatedDuj;
    let prepared = PreparedSolver::new(generated).unwrap();
    let complete = CompleteSolver::new(generated).unwrap();
    let mut rng = SplitMix64::new(31);
    let (mut some, mut zero_some) = (0, 0);
    for _ in 0..150 {
        let q = uniform_q(generated, &mut rng, (0.2, 1.5), (-PI, PI));
        let pose = generated.fk_unchecked(&q);
        let seed: Vec<f64> = q.iter().map(|v| v + 1e-3).collect();
        let all = complete.solve(&pose).unwrap().solutions;
        if let Some(s) = prepared.on_seed_branch(&pose, &seed).unwrap() {
            some += 1;
            assert!(max_diff(generated, &s.joints, &q) < 1e-6, "{s:?} vs {q:?}");
            assert!(
                all.iter()
                    .any(|a| max_diff(generated, &a.joints, &s.joints) < 1e-7)
            );
        }
        if let Some(s) = prepared.on_seed_branch(&pose, &[0.0; 6]).unwrap() {
            zero_some += 1;
            assert!(
                all.iter()
                    .any(|a| max_diff(generated, &a.joints, &s.joints) < 1e-7)
            );
        }
    }
    assert!(some > 50 && zero_some > 20, "{some} / {zero_some} of 150");
    // Not applicable to other arms.
    let cyl = robot("cylindrical1-duj");
    let p = PreparedSolver::new(&cyl).unwrap();
    let pose = cyl.fk_unchecked(&[0.2, 0.3, 0.8, 0.1, 0.2, 0.3]);
    assert!(p.on_seed_branch(&pose, &[0.0; 6]).unwrap().is_none());
}
