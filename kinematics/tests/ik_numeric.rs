//! The numeric solver (damped least squares / Levenberg–Marquardt, `ik::numeric`) on the
//! UR5e (no closed form), the PUMA 560 and the paper's DUJ robots.
//!
//! Reference facts used (none are outputs of the solver under test): targets are forward
//! kinematics of known joint vectors, so an exact solution exists; the PUMA 560 has 8
//! inverse solutions for a generic reachable pose (Craig, Introduction to Robotics, §4.7);
//! the UR5e (a 6R arm with three parallel axes) likewise has 8 (Hawkins, "Analytic inverse
//! kinematics for the Universal Robots UR-5/UR-10 arms", 2013).

mod common;

use std::f64::consts::PI;

use common::{DUJ_ROBOTS, robot, uniform_q};

use kinematics::ik::numeric::{self, NumericOptions, SplitMix64};
use kinematics::ik::{IkError, Method};
use kinematics::nalgebra::Matrix4;
use kinematics::{DhRobot, Kinematics, KinematicsError};

fn robot_text(name: &str) -> String {
    std::fs::read_to_string(common::robot_path(name)).unwrap()
}

fn random_q(rng: &mut SplitMix64, n: usize) -> Vec<f64> {
    (0..n).map(|_| rng.uniform(-PI, PI)).collect()
}

fn fk_errors(robot: &dyn Kinematics, q: &[f64], target: &Matrix4<f64>) -> (f64, f64) {
    let t = robot.fk(q).unwrap();
    let dp = (t.fixed_view::<3, 1>(0, 3) - target.fixed_view::<3, 1>(0, 3)).norm();
    let r = t.fixed_view::<3, 3>(0, 0).transpose() * target.fixed_view::<3, 3>(0, 0);
    let angle = ((r.trace() - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
    (dp, angle)
}

/// Every returned solution must close FK to the tolerance, independently re-measured here.
fn assert_solution(robot: &dyn Kinematics, s: &kinematics::ik::Solution, target: &Matrix4<f64>) {
    assert_eq!(s.method, Method::Numeric);
    assert!(s.joints.iter().all(|x| x.is_finite()));
    let (dp, da) = fk_errors(robot, &s.joints, target);
    assert!(dp < 1e-9, "{}: position error {dp}", robot.name());
    // acos loses precision near 0: 1e-7 rad is its resolution at f64.
    assert!(da < 1e-7, "{}: orientation error {da}", robot.name());
    assert!(s.position_error < 1e-9 && s.orientation_error < 1e-9);
}

#[test]
fn converges_from_nearby_seeds_on_ur5e_and_puma() {
    let opts = NumericOptions::default();
    for name in ["ur5e", "puma560"] {
        let r = robot(name);
        let mut rng = SplitMix64::new(11);
        let mut iterations = Vec::new();
        for _ in 0..40 {
            let q = random_q(&mut rng, 6);
            let t = r.fk(&q).unwrap();
            let seed: Vec<f64> = q.iter().map(|x| x + rng.uniform(-0.1, 0.1)).collect();
            let s = numeric::solve(&r, &t, &seed, &opts)
                .unwrap_or_else(|e| panic!("{name}: {e} from a seed 0.1 rad away"));
            assert_solution(&r, &s, &t);
            iterations.push(s.iterations);
        }
        iterations.sort();
        // Gauss–Newton tail: a handful of iterations from 0.1 rad away.
        assert!(
            iterations[iterations.len() / 2] <= 10,
            "{name}: median iterations {iterations:?}"
        );
    }
}

#[test]
fn converges_from_far_seeds_most_of_the_time() {
    let opts = NumericOptions::default();
    for name in ["ur5e", "puma560"] {
        let r = robot(name);
        let mut rng = SplitMix64::new(12);
        let (mut ok, mut total) = (0, 0);
        for _ in 0..40 {
            let q = random_q(&mut rng, 6);
            let t = r.fk(&q).unwrap();
            let seed = random_q(&mut rng, 6);
            total += 1;
            match numeric::solve(&r, &t, &seed, &opts) {
                Ok(s) => {
                    assert_solution(&r, &s, &t);
                    ok += 1;
                }
                Err(IkError::NotConverged {
                    position_error,
                    orientation_error,
                    ..
                }) => {
                    // A local minimum: reported with finite, non-zero errors.
                    assert!(position_error.is_finite() && orientation_error.is_finite());
                    assert!(position_error > 1e-10 || orientation_error > 1e-10);
                }
                Err(e) => panic!("{name}: unexpected error {e}"),
            }
        }
        // A local method from uniformly random seeds: most, not all, runs converge (measured
        // 78% for the UR5e, 96% for the PUMA with these seeds).
        assert!(
            ok * 10 >= total * 7,
            "{name}: only {ok}/{total} converged from random seeds"
        );
    }
}

#[test]
fn many_start_finds_the_eight_puma_and_ur5e_solutions() {
    let opts = NumericOptions {
        max_iterations: 60,
        ..NumericOptions::default()
    };
    for name in ["puma560", "ur5e"] {
        let r = robot(name);
        let mut rng = SplitMix64::new(13);
        for _ in 0..2 {
            // Keep away from the wrist/elbow singularities where solutions merge.
            let q = [
                rng.uniform(-PI, PI),
                rng.uniform(-PI, PI),
                rng.uniform(0.3, 2.5),
                rng.uniform(-PI, PI),
                rng.uniform(0.4, 2.5),
                rng.uniform(-PI, PI),
            ];
            let t = r.fk(&q).unwrap();
            let set = numeric::many_start(&r, &t, 150, 99, &opts);
            for s in &set {
                assert_solution(&r, s, &t);
            }
            for (i, a) in set.iter().enumerate() {
                for b in &set[i + 1..] {
                    assert!(numeric::joint_distance(&r, &a.joints, &b.joints) > 1e-6);
                }
            }
            assert!(
                set.iter()
                    .any(|s| numeric::joint_distance(&r, &s.joints, &q) < 1e-6),
                "{name}: generating configuration not found"
            );
            assert_eq!(set.len(), 8, "{name}: q = {q:?}");
        }
    }
}

#[test]
fn stays_finite_and_bounded_near_singularities() {
    let opts = NumericOptions::default();
    let puma = robot("puma560");
    let ur5e = robot("ur5e");
    // Singular configurations: PUMA wrist (θ5 = 0), PUMA elbow stretched; UR5e wrist
    // (q5 = 0), UR5e elbow (q3 = 0), UR5e shoulder (wrist centre on axis 1 is not at a
    // simple angle, so use the wrist and elbow cases).
    let cases: Vec<(&DhRobot, [f64; 6])> = vec![
        (&puma, [0.3, -0.5, 0.7, 0.4, 0.0, 0.2]),
        (&puma, [0.3, -0.5, 0.7, 0.4, 1e-7, 0.2]),
        (&ur5e, [0.3, -1.0, 1.2, 0.4, 0.0, 0.2]),
        (&ur5e, [0.3, -1.0, 0.0, 0.4, 0.9, 0.2]),
        (&ur5e, [0.3, -1.0, 1e-7, 0.4, 1e-7, 0.2]),
    ];
    let mut exact = 0;
    for (r, q) in cases {
        let t = r.fk(&q).unwrap();
        // Targets at, and slightly off, the singular pose (the off one pushed along a
        // direction the singular arm cannot move in: beyond the stretched elbow).
        let mut off = t;
        let p = t.fixed_view::<3, 1>(0, 3).into_owned();
        let outward = p / p.norm() * 1e-3;
        off[(0, 3)] += outward.x;
        off[(1, 3)] += outward.y;
        off[(2, 3)] += outward.z;
        for target in [t, off] {
            let mut rng = SplitMix64::new(3);
            for _ in 0..4 {
                let seed: Vec<f64> = q.iter().map(|x| x + rng.uniform(-0.3, 0.3)).collect();
                let (result, trace) = numeric::solve_traced(r, &target, &seed, &opts);
                for it in &trace {
                    assert!(it.position_error.is_finite() && it.orientation_error.is_finite());
                    assert!(it.step.is_finite() && it.step <= opts.max_step * (1.0 + 1e-12));
                    assert!(it.damping.is_finite() && it.damping >= 0.0);
                }
                match result {
                    Ok(s) => assert_solution(r, &s, &target),
                    Err(IkError::NotConverged {
                        position_error,
                        orientation_error,
                        ..
                    }) => assert!(position_error.is_finite() && orientation_error.is_finite()),
                    Err(e) => panic!("{}: unexpected {e}", r.name()),
                }
            }
        }
        // At the exact singular pose itself the solver must still get there (the target is
        // reachable; damping only slows the weak direction). At the doubly singular UR5e pose
        // (stretched elbow on the workspace boundary and aligned wrist) the residual can stall
        // just above the 1e-10 tolerance.
        let seed: Vec<f64> = q.iter().map(|x| x + 0.05).collect();
        match numeric::solve(r, &t, &seed, &opts) {
            Ok(s) => {
                assert_solution(r, &s, &t);
                exact += 1;
            }
            Err(IkError::NotConverged {
                position_error,
                orientation_error,
                ..
            }) => {
                assert!(
                    position_error < 1e-8 && orientation_error < 1e-8,
                    "{}",
                    r.name()
                );
            }
            Err(e) => panic!("{}: {e}", r.name()),
        }
    }
    assert!(
        exact >= 4,
        "only {exact}/5 singular poses solved to tolerance"
    );
}

#[test]
fn respects_joint_limits() {
    // PUMA 560 with hard limits on θ2 and θ5 (added to the shipped file).
    let text = robot_text("puma560")
        .replacen(
            "name = \"theta2\"\nkind = \"revolute\"",
            "name = \"theta2\"\nkind = \"revolute\"\nlimits = [-60, 60]",
            1,
        )
        .replacen(
            "name = \"theta5\"\nkind = \"revolute\"",
            "name = \"theta5\"\nkind = \"revolute\"\nlimits = [10, 100]",
            1,
        );
    let r = DhRobot::from_toml(&text, "puma560-limited.toml").unwrap();
    let limits: Vec<_> = r.model().joints.iter().map(|j| j.limits).collect();
    assert!(limits[1].is_some() && limits[4].is_some());
    let opts = NumericOptions::default();
    let mut rng = SplitMix64::new(21);
    let mut converged = 0;
    for _ in 0..30 {
        let q = [
            rng.uniform(-PI, PI),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-PI, PI),
            rng.uniform(-PI, PI),
            rng.uniform(0.2, 1.7),
            rng.uniform(-PI, PI),
        ];
        let t = r.fk(&q).unwrap();
        // Seeds partly outside the limits: they are clamped in first.
        let seed = [q[0] + 0.2, 1.5, q[2] - 0.2, q[3], -0.5, q[5]];
        match numeric::solve(&r, &t, &seed, &opts) {
            Ok(s) => {
                assert_solution(&r, &s, &t);
                assert!(s.within_limits, "joints {:?}", s.joints);
                for (x, l) in s.joints.iter().zip(&limits) {
                    if let Some(l) = l {
                        assert!(*x >= l.min - 1e-12 && *x <= l.max + 1e-12);
                    }
                }
                converged += 1;
            }
            Err(IkError::NotConverged { .. }) => {}
            Err(e) => panic!("unexpected {e}"),
        }
    }
    assert!(
        converged >= 20,
        "only {converged}/30 converged inside the limits"
    );

    // A target none of whose 8 solutions (found on the unlimited robot) lies inside the
    // limits must never be "solved" by the limited robot.
    let unlimited = robot("puma560");
    let inside = |q: &[f64]| {
        q[1].abs() <= 60f64.to_radians()
            && q[4] >= 10f64.to_radians()
            && q[4] <= 100f64.to_radians()
    };
    let mut tested = 0;
    let mut rng = SplitMix64::new(22);
    for _ in 0..20 {
        let q: Vec<f64> = (0..6).map(|_| rng.uniform(-PI, PI)).collect();
        let t = unlimited.fk(&q).unwrap();
        let all = numeric::many_start(&unlimited, &t, 60, 5, &opts);
        if all.len() != 8 || all.iter().any(|s| inside(&s.joints)) {
            continue;
        }
        tested += 1;
        for k in 0..4 {
            let seed: Vec<f64> = q.iter().map(|x| x + 0.1 * k as f64).collect();
            match numeric::solve(&r, &t, &seed, &opts) {
                Ok(s) => panic!("solved outside the limits: {:?}", s.joints),
                Err(IkError::NotConverged { .. }) => {}
                Err(e) => panic!("unexpected {e}"),
            }
        }
        if tested == 2 {
            break;
        }
    }
    assert!(
        tested >= 1,
        "no test pose with every solution outside the limits"
    );
}

#[test]
fn prismatic_limit_r_nonnegative_is_kept() {
    let r = robot("cylindrical1-duj");
    let opts = NumericOptions::default();
    let mut rng = SplitMix64::new(31);
    for _ in 0..10 {
        let q = [
            rng.uniform(-0.5, 0.5),
            rng.uniform(-PI, PI),
            rng.uniform(0.2, 1.0),
            rng.uniform(-PI, PI),
            rng.uniform(-0.8, 0.8),
            rng.uniform(-0.8, 0.8),
        ];
        let t = r.fk(&q).unwrap();
        let (result, _) = numeric::solve_traced(&r, &t, &[0.0, 0.0, -1.0, 0.0, 0.0, 0.0], &opts);
        if let Ok(s) = result {
            assert!(s.joints[2] >= 0.0 && s.within_limits);
            assert_solution(&r, &s, &t);
        }
    }
}

#[test]
fn works_for_non_six_dof_robots() {
    // The DUJ wrist alone: 3 joints, 6 residuals (least squares); reachable targets converge.
    let r = robot("duj-wrist");
    let opts = NumericOptions::default();
    let mut rng = SplitMix64::new(41);
    for _ in 0..10 {
        let q: Vec<f64> = (0..3).map(|_| rng.uniform(-0.8, 0.8)).collect();
        let t = r.fk(&q).unwrap();
        let seed: Vec<f64> = q.iter().map(|x| x + rng.uniform(-0.3, 0.3)).collect();
        let s = numeric::solve(&r, &t, &seed, &opts).unwrap();
        assert_solution(&r, &s, &t);
    }
    // An arbitrary pose is not reachable by 3 joints: a typed NotConverged, finite errors.
    let mut t = Matrix4::identity();
    t[(0, 3)] = 0.5;
    match numeric::solve(&r, &t, &[0.1, 0.1, 0.1], &opts) {
        Err(IkError::NotConverged {
            position_error,
            orientation_error,
            iterations,
        }) => {
            assert!(position_error > 0.4 && position_error.is_finite());
            assert!(orientation_error.is_finite() && iterations > 0);
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let r = robot("ur5e");
    let opts = NumericOptions::default();
    let good = r.fk(&[0.1; 6]).unwrap();
    let seed = [0.0; 6];

    let mut nan = good;
    nan[(1, 2)] = f64::NAN;
    assert!(matches!(
        numeric::solve(&r, &nan, &seed, &opts),
        Err(IkError::NonFinitePose { row: 1, col: 2, .. })
    ));
    let mut inf = good;
    inf[(0, 3)] = f64::INFINITY;
    assert!(matches!(
        numeric::solve(&r, &inf, &seed, &opts),
        Err(IkError::NonFinitePose { row: 0, col: 3, .. })
    ));
    let mut skew = good;
    skew[(0, 0)] *= 1.01;
    assert!(matches!(
        numeric::solve(&r, &skew, &seed, &opts),
        Err(IkError::NotARotation { .. })
    ));
    let mut mirror = good;
    for c in 0..3 {
        mirror[(c, 0)] = -mirror[(c, 0)];
    }
    assert!(matches!(
        numeric::solve(&r, &mirror, &seed, &opts),
        Err(IkError::NotARotation { .. })
    ));
    let mut last = good;
    last[(3, 0)] = 0.5;
    assert!(matches!(
        numeric::solve(&r, &last, &seed, &opts),
        Err(IkError::NotHomogeneous(_))
    ));
    assert!(matches!(
        numeric::solve(&r, &good, &[0.0; 5], &opts),
        Err(IkError::Joints(KinematicsError::JointCount {
            expected: 6,
            got: 5,
            ..
        }))
    ));
    assert!(matches!(
        numeric::solve(&r, &good, &[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0], &opts),
        Err(IkError::Joints(KinematicsError::NonFiniteJoint {
            index: 2,
            ..
        }))
    ));
    let bad_opts = NumericOptions {
        position_tolerance: -1.0,
        ..NumericOptions::default()
    };
    assert!(matches!(
        numeric::solve(&r, &good, &seed, &bad_opts),
        Err(IkError::Unsupported(_))
    ));
    assert!(numeric::many_start(&r, &nan, 5, 1, &opts).is_empty());
}

#[test]
fn solves_the_paper_robots() {
    // Every DUJ manipulator, from seeds 0.2 rad / 0.05 m away.
    let opts = NumericOptions::default();
    for name in DUJ_ROBOTS {
        let r = robot(name);
        let mut rng = SplitMix64::new(51);
        for _ in 0..8 {
            let q = uniform_q(&r, &mut rng, (0.3, 1.0), (-0.8, 0.8));
            let t = r.fk(&q).unwrap();
            let seed: Vec<f64> = q.iter().map(|x| x + rng.uniform(-0.05, 0.05)).collect();
            let s = numeric::solve(&r, &t, &seed, &opts).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_solution(&r, &s, &t);
        }
    }
}

/// Release-mode timing of `numeric::solve` (seeds 0.1 rad away and uniformly random), 1000
/// random poses per robot: `cargo test --release -p kinematics --test ik_numeric -- --ignored
/// --nocapture`.
#[test]
#[ignore]
fn numeric_timings() {
    let opts = NumericOptions::default();
    for name in ["ur5e", "puma560", "articulated-duj"] {
        let r = robot(name);
        let mut rng = SplitMix64::new(61);
        let (mut near, mut far, mut far_ok, mut iters) = (Vec::new(), Vec::new(), 0, Vec::new());
        for _ in 0..1000 {
            let q = random_q(&mut rng, 6);
            let t = r.fk(&q).unwrap();
            let seed: Vec<f64> = q.iter().map(|x| x + rng.uniform(-0.1, 0.1)).collect();
            let t0 = std::time::Instant::now();
            let s = numeric::solve(&r, &t, &seed, &opts);
            near.push(t0.elapsed().as_secs_f64() * 1e6);
            if let Ok(s) = s {
                iters.push(s.iterations);
            }
            let seed = random_q(&mut rng, 6);
            let t0 = std::time::Instant::now();
            far_ok += usize::from(numeric::solve(&r, &t, &seed, &opts).is_ok());
            far.push(t0.elapsed().as_secs_f64() * 1e6);
        }
        near.sort_by(f64::total_cmp);
        far.sort_by(f64::total_cmp);
        iters.sort();
        eprintln!(
            "SUMMARY numeric {name}: near seed median {:.1} µs (p99 {:.1}), {} iterations median, {}/1000 converged; random seed median {:.1} µs, {far_ok}/1000 converged",
            near[500],
            near[990],
            iters[iters.len() / 2],
            iters.len(),
            far[500]
        );
    }
}
