//! The per-robot IK set-up cache ([`kinematics::ik::prepared::IkCache`],
//! `Kinematics::ik_cache`): the driver, the free iterative method and the prepared solvers give
//! bit for bit the answers of the uncached path (the same robot behind a wrapper that provides
//! no cache, so every call prepares afresh), for a generated robot and a `DhRobot`; two
//! `DhRobot`s of different models used alternately each get their own answers; a robot whose
//! set-up fails gets the same error on every call.

mod common;

use std::f64::consts::PI;

use common::{robot, robot_path, uniform_q};
use kinematics::ik::complete::CompleteSolver;
use kinematics::ik::iterative::{self, IterativeOptions};
use kinematics::ik::numeric::SplitMix64;
use kinematics::ik::prepared::{IkCache, PreparedIteration, PreparedSolver};
use kinematics::ik::solver::{self, SolveOptions};
use kinematics::model::RobotModel;
use kinematics::nalgebra::Matrix4;
use kinematics::schema::plan::GeometricPlan;
use kinematics::{DhRobot, Kinematics};

/// `robot` without a set-up cache: every trait method forwarded except `ik_cache` (the
/// default, `None`), so the solvers prepare on every call.
struct Uncached<'a>(&'a dyn Kinematics);

impl Kinematics for Uncached<'_> {
    fn model(&self) -> &RobotModel {
        self.0.model()
    }
    fn fk_unchecked(&self, q: &[f64]) -> Matrix4<f64> {
        self.0.fk_unchecked(q)
    }
    fn jacobian_unchecked(&self, q: &[f64], out: &mut [f64]) {
        self.0.jacobian_unchecked(q, out)
    }
    fn det_unchecked(&self, q: &[f64]) -> f64 {
        self.0.det_unchecked(q)
    }
    fn forearm_unchecked(&self, q: &[f64]) -> Option<Matrix4<f64>> {
        self.0.forearm_unchecked(q)
    }
    fn wrist_unchecked(&self, q: &[f64]) -> Option<Matrix4<f64>> {
        self.0.wrist_unchecked(q)
    }
    fn geometric_plan(&self) -> Option<&GeometricPlan> {
        self.0.geometric_plan()
    }
    fn general6r(&self) -> Option<&kinematics::ik::general6r::General6r> {
        self.0.general6r()
    }
}

/// Reachable poses (FK of uniform joints) and a few out of reach.
fn poses(robot: &dyn Kinematics, n: usize, seed: u64) -> Vec<Matrix4<f64>> {
    let mut rng = SplitMix64::new(seed);
    let mut out: Vec<Matrix4<f64>> = (0..n)
        .map(|_| robot.fk_unchecked(&uniform_q(robot, &mut rng, (0.2, 1.5), (-PI, PI))))
        .collect();
    for x in [2.5, 4.0] {
        let mut far = Matrix4::identity();
        far[(0, 3)] = x;
        out.push(far);
    }
    out
}

/// How the cache's entries stand (its `Debug` form).
fn cache_state(robot: &dyn Kinematics) -> String {
    format!("{:?}", robot.ik_cache().expect("robot provides a cache"))
}

/// Every cached entry point against the uncached one on `n` poses, compared with `==` (the
/// same code path on the same data: identical floating-point results).
fn cached_equals_uncached(robot: &dyn Kinematics, n: usize) {
    let plain = Uncached(robot);
    assert!(plain.ik_cache().is_none());
    let name = robot.name().to_string();
    let targets = poses(robot, n, 0xcac4e);
    let seed = [0.1, -0.4, 0.8, 0.3, -0.2, 0.5];
    let other_opts = SolveOptions {
        iterative: IterativeOptions {
            newton_threshold: None,
            ..IterativeOptions::default()
        },
        ..SolveOptions::default()
    };
    let iterative_only = SolveOptions {
        complete: false,
        ..SolveOptions::default()
    };
    let fresh = PreparedSolver::new(&plain).unwrap();
    for (k, t) in targets.iter().enumerate() {
        // Twice each: the first call may build the cache, the second reads it.
        for _ in 0..2 {
            assert_eq!(
                solver::solve_all(robot, t),
                solver::solve_all(&plain, t),
                "{name} pose {k}: solve_all"
            );
        }
        assert_eq!(
            solver::solve_all_with_completeness(robot, t, &other_opts),
            solver::solve_all_with_completeness(&plain, t, &other_opts),
            "{name} pose {k}: solve_all, non-default iteration options"
        );
        assert_eq!(
            solver::solve_all_with(robot, t, &iterative_only),
            solver::solve_all_with(&plain, t, &iterative_only),
            "{name} pose {k}: solve_all, iterative method only"
        );
        assert_eq!(
            solver::solve_nearest(robot, t, &seed),
            solver::solve_nearest(&plain, t, &seed),
            "{name} pose {k}: solve_nearest"
        );
        let opts = IterativeOptions::default();
        assert_eq!(
            iterative::iterate(robot, t, &opts),
            iterative::iterate(&plain, t, &opts),
            "{name} pose {k}: iterate"
        );
        let cached = PreparedSolver::for_robot(robot).unwrap();
        assert_eq!(
            cached.solve_modulo_turns(t),
            fresh.solve_modulo_turns(t),
            "{name} pose {k}: PreparedSolver::for_robot"
        );
        assert_eq!(
            cached.nearest(t, &seed),
            fresh.nearest(t, &seed),
            "{name} pose {k}: PreparedSolver::for_robot nearest"
        );
        assert_eq!(
            PreparedIteration::for_robot(robot)
                .unwrap()
                .iterate(t, &opts)
                .unwrap(),
            fresh.iteration().iterate(t, &opts).unwrap(),
            "{name} pose {k}: PreparedIteration::for_robot"
        );
        assert_eq!(
            CompleteSolver::for_robot(robot).unwrap().certificate(t),
            fresh.complete().certificate(t),
            "{name} pose {k}: CompleteSolver::for_robot"
        );
    }
    // The cached paths were taken: every entry is built.
    let state = cache_state(robot);
    assert!(!state.contains("empty"), "{name}: {state}");
    assert!(state.contains("Iterative"), "{name}: {state}");
}

#[test]
fn generated_robot_cached_answers_equal_uncached() {
    cached_equals_uncached(&robots::ArticulatedDuj, 150);
}

#[test]
fn dh_robot_cached_answers_equal_uncached() {
    let r = robot("articulated-duj");
    assert!(
        cache_state(&r).matches("empty").count() == 4,
        "fresh robot, fresh cache"
    );
    cached_equals_uncached(&r, 150);
    // A clone carries the entries built so far (same model) and answers the same.
    let c = r.clone();
    assert_eq!(cache_state(&c), cache_state(&r));
    let t = r.fk_unchecked(&[0.3, -0.5, 0.9, 0.2, 0.4, -0.3]);
    assert_eq!(solver::solve_all(&c, &t), solver::solve_all(&r, &t));
}

/// `articulated-duj` with `L2` changed (1.0 → `l2` m) and renamed.
fn articulated_with_l2(l2: &str, name: &str) -> DhRobot {
    let source = std::fs::read_to_string(robot_path("articulated-duj")).unwrap();
    let changed = source
        .replacen("L2 = 1.0", &format!("L2 = {l2}"), 1)
        .replacen(
            "name = \"articulated-duj\"",
            &format!("name = \"{name}\""),
            1,
        );
    assert_ne!(changed, source);
    DhRobot::from_toml(&changed, name).unwrap()
}

#[test]
fn two_robots_used_alternately_get_their_own_answers() {
    // The same name too: nothing may tell the two apart but their models.
    let a = articulated_with_l2("1.0", "articulated");
    let b = articulated_with_l2("0.85", "articulated");
    assert_ne!(a.model(), b.model());
    let (pa, pb) = (poses(&a, 60, 11), poses(&b, 60, 12));
    let (plain_a, plain_b) = (Uncached(&a), Uncached(&b));
    let (fresh_a, fresh_b) = (
        PreparedSolver::new(&plain_a).unwrap(),
        PreparedSolver::new(&plain_b).unwrap(),
    );
    let mut differ = 0;
    for (ta, tb) in pa.iter().zip(&pb) {
        for (robot, fresh, t) in [(&a, &fresh_a, ta), (&b, &fresh_b, tb), (&a, &fresh_a, tb)] {
            let got = solver::solve_all(robot, t);
            assert_eq!(got, fresh.solve_all(t));
            // Each solution reaches the pose on its own robot (checked here by FK).
            for s in got.iter().flatten() {
                let err = (robot.fk_unchecked(&s.joints) - t).amax();
                assert!(err < 1e-8, "FK error {err:e}");
            }
            let opts = IterativeOptions::default();
            assert_eq!(
                iterative::iterate(robot, t, &opts),
                iterative::iterate(&Uncached(robot), t, &opts)
            );
        }
        // The robots really differ on the same pose.
        if solver::solve_all(&a, tb) != solver::solve_all(&b, tb) {
            differ += 1;
        }
    }
    assert!(
        differ >= 60,
        "only {differ} poses of b solved differently on a and on b"
    );
}

#[test]
fn failed_setup_gives_the_same_error_on_every_call() {
    // Zero wrist offset: the complete solver prepares, the prepared iteration refuses (the
    // wrist decouples). PUMA 560: no `[ik]` section, neither prepares.
    for name in ["articulated-duj-zero-offset", "puma560"] {
        let r = robot(name);
        let plain = Uncached(&r);
        let expected = PreparedSolver::new(&plain).unwrap_err();
        let expected_iteration = PreparedIteration::new(&plain).unwrap_err();
        let expected_complete = CompleteSolver::new(&plain).map(|_| ());
        for _ in 0..3 {
            assert_eq!(
                PreparedSolver::for_robot(&r).unwrap_err(),
                expected,
                "{name}"
            );
            assert_eq!(
                PreparedIteration::for_robot(&r).unwrap_err(),
                expected_iteration,
                "{name}"
            );
            assert_eq!(
                CompleteSolver::for_robot(&r).map(|_| ()),
                expected_complete,
                "{name}"
            );
            assert_eq!(
                iterative::iterate(&r, &Matrix4::identity(), &IterativeOptions::default()),
                iterative::iterate(&plain, &Matrix4::identity(), &IterativeOptions::default()),
                "{name}"
            );
        }
        // The failures are kept (built entries), not recomputed.
        let state = cache_state(&r);
        assert!(!state.contains("empty"), "{name}: {state}");
    }
}

#[test]
fn a_static_cache_starts_empty() {
    static CACHE: IkCache = IkCache::new();
    assert_eq!(format!("{CACHE:?}").matches("empty").count(), 4);
}
