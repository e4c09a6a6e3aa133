//! The industrial arms (every built-in six-revolute robot without an `[ik]` section whose
//! structure admits a closed form): `solve_all` returns every real solution in closed form.
//!
//! Per robot, 10,000 random configurations, 30% of them with one or two joints exactly at 0,
//! ±90° or 180°: the generating configuration is among the solutions (unless it is singular,
//! |det J| below [`SINGULAR_DET`]), every solution closes FK to 1e-10 m / 1e-10 rad, there are
//! at most 8 solutions modulo 2π, and the method is `closed-form`. On a sample of poses an
//! independent reference, a many-start damped-Newton search written here (not the library's
//! numeric solver), finds nothing the closed form misses.

use kinematics_tests::wrapped_distance;
use std::f64::consts::{FRAC_PI_2, PI};

use kinematics::Kinematics;
use kinematics::ik::limits::Representatives;
use kinematics::ik::solver::{self, SolveOptions, Strategy};
use kinematics::ik::{Method, Solution};
use kinematics::model::JointKind;
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};
use rand::Rng;
use rand::rngs::StdRng;

const POSES: usize = 10_000;
const REFERENCE_POSES: usize = 25;
const REFERENCE_STARTS: usize = 300;
const FK_TOL: f64 = 1e-10;
/// Below this |det J| (m³, arms of about a metre) a configuration counts as singular: its
/// solutions may form a continuum, of which the solver returns representatives.
const SINGULAR_DET: f64 = 1e-7;

/// The robots this test covers: six revolute joints and a closed form found from the DH
/// table.
fn industrial() -> Vec<&'static robots::Builtin> {
    robots::BUILTIN
        .iter()
        .filter(|b| {
            let m = b.generated.model();
            m.joints.len() == 6
                && m.joints.iter().all(|j| j.kind == JointKind::Revolute)
                && matches!(solver::strategy(b.generated), Ok(Strategy::Geometric(_)))
        })
        .collect()
}

fn one_per_turn() -> SolveOptions {
    SolveOptions {
        representatives: Representatives::OnePerTurn,
        ..SolveOptions::default()
    }
}

/// A configuration: uniform angles, and in 30% of draws one or two joints set exactly to one
/// of 0, ±90°, 180°.
fn draw(rng: &mut StdRng) -> [f64; 6] {
    let mut q = [0.0; 6];
    for x in &mut q {
        *x = rng.random_range(-PI..PI);
    }
    if rng.random_bool(0.3) {
        let special = [0.0, FRAC_PI_2, -FRAC_PI_2, PI];
        for _ in 0..rng.random_range(1..=2) {
            q[rng.random_range(0..6)] = special[rng.random_range(0..4)];
        }
    }
    q
}

fn contains(sols: &[Solution], q: &[f64], tol: f64) -> bool {
    sols.iter().any(|s| wrapped_distance(&s.joints, q) < tol)
}

#[test]
fn the_industrial_robots_are_covered() {
    let names: Vec<&str> = industrial().iter().map(|b| b.name).collect();
    for expected in ["puma560", "ur5e"] {
        assert!(
            names.contains(&expected),
            "{expected} missing from {names:?}"
        );
    }
}

#[test]
fn every_generating_configuration_is_found_in_closed_form() {
    let opts = one_per_turn();
    for builtin in industrial() {
        let robot = builtin.generated;
        let mut rng = kinematics_tests::rng(0x1ad5 ^ builtin.name.len() as u64);
        let (mut singular, mut max_count) = (0, 0);
        for _ in 0..POSES {
            let q = draw(&mut rng);
            let pose = robot.fk_unchecked(&q);
            let det = robot.det_unchecked(&q);
            let sols = match solver::solve_all_with(robot, &pose, &opts) {
                Ok(s) => s,
                Err(e) => panic!("{}: q = {q:?} (det {det:.3e}): {e}", builtin.name),
            };
            max_count = max_count.max(sols.len());
            assert!(
                sols.len() <= 8,
                "{}: {} solutions",
                builtin.name,
                sols.len()
            );
            for s in &sols {
                assert_eq!(s.method, Method::ClosedForm, "{}", builtin.name);
                assert!(
                    s.position_error <= FK_TOL && s.orientation_error <= FK_TOL,
                    "{}: q = {q:?}: solution {:?} misses FK by {:.2e} m / {:.2e} rad",
                    builtin.name,
                    s.joints,
                    s.position_error,
                    s.orientation_error
                );
            }
            if det.abs() < SINGULAR_DET {
                singular += 1;
                // A singular pose: q is a returned solution (loosely: near a double root the
                // pose determines q only to about sqrt(ε)), or it lies on a flagged continuum
                // through a returned representative (equal on every joint the continuum does
                // not move).
                let on_continuum = sols.iter().any(|s| {
                    s.continuum.as_ref().is_some_and(|c| {
                        (0..6)
                            .filter(|j| !c.joints.contains(j))
                            .all(|j| wrapped_distance(&s.joints[j..=j], &q[j..=j]) < 1e-6)
                    })
                });
                assert!(
                    on_continuum || contains(&sols, &q, 1e-4),
                    "{}: singular q = {q:?} (det {det:.3e}) neither returned nor on a flagged continuum: {:?}",
                    builtin.name,
                    sols.iter()
                        .map(|s| (&s.joints, &s.continuum))
                        .collect::<Vec<_>>()
                );
                continue;
            }
            assert!(
                contains(&sols, &q, 1e-7),
                "{}: generating q = {q:?} (det {det:.3e}) not among {:?}",
                builtin.name,
                sols.iter().map(|s| &s.joints).collect::<Vec<_>>()
            );
        }
        println!(
            "{}: {POSES} poses, {singular} singular, at most {max_count} solutions",
            builtin.name
        );
    }
}

/// Rotation vector of `r` (axis · angle), accurate enough for a convergence test.
fn rotation_vector(r: &Matrix3<f64>) -> Vector3<f64> {
    let v = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let s = 0.5 * v.norm();
    let c = 0.5 * (r.trace() - 1.0);
    let angle = s.atan2(c);
    if s < 1e-12 {
        if c > 0.0 {
            return 0.5 * v;
        }
        // Half-turn: the axis is the dominant column of R + I.
        let m = r + Matrix3::identity();
        let k = (0..3)
            .max_by(|&a, &b| m.column(a).norm().total_cmp(&m.column(b).norm()))
            .unwrap_or(0);
        return m.column(k).normalize() * PI;
    }
    v * (angle / (2.0 * s))
}

/// Damped Newton on the 6-vector error (position, rotation vector), from `q`.
fn newton(robot: &dyn Kinematics, target: &Matrix4<f64>, mut q: [f64; 6]) -> Option<[f64; 6]> {
    let rt = target.fixed_view::<3, 3>(0, 0).into_owned();
    let pt = Vector3::new(target[(0, 3)], target[(1, 3)], target[(2, 3)]);
    let mut jac = [0.0; 36];
    for _ in 0..60 {
        let t = robot.fk_unchecked(&q);
        let r = t.fixed_view::<3, 3>(0, 0).into_owned();
        let p = Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]);
        let dp = pt - p;
        let dw = rotation_vector(&(rt * r.transpose()));
        let err = Vector6::new(dp.x, dp.y, dp.z, dw.x, dw.y, dw.z);
        if err.norm() < 1e-12 {
            return Some(q);
        }
        robot.jacobian_unchecked(&q, &mut jac);
        let j = Matrix6::from_column_slice(&jac);
        let jt = j.transpose();
        let step = (jt * j + Matrix6::identity() * 1e-9)
            .lu()
            .solve(&(jt * err))?;
        let scale = (0.5 / step.amax()).min(1.0);
        for i in 0..6 {
            q[i] += scale * step[i];
        }
    }
    None
}

#[test]
fn an_independent_many_start_search_finds_nothing_more() {
    let opts = one_per_turn();
    for builtin in industrial() {
        let robot = builtin.generated;
        let mut rng = kinematics_tests::rng(0x7e57 ^ builtin.name.len() as u64);
        let mut reference_roots = 0;
        for _ in 0..REFERENCE_POSES {
            let q = draw(&mut rng);
            if robot.det_unchecked(&q).abs() < SINGULAR_DET {
                continue;
            }
            let pose = robot.fk_unchecked(&q);
            let sols = solver::solve_all_with(robot, &pose, &opts).unwrap();
            let mut roots: Vec<[f64; 6]> = Vec::new();
            for _ in 0..REFERENCE_STARTS {
                let mut start = [0.0; 6];
                for x in &mut start {
                    *x = rng.random_range(-PI..PI);
                }
                if let Some(root) = newton(robot, &pose, start)
                    && robot.det_unchecked(&root).abs() >= SINGULAR_DET
                    && !roots.iter().any(|r| wrapped_distance(r, &root) < 1e-6)
                {
                    roots.push(root);
                }
            }
            reference_roots += roots.len();
            for root in &roots {
                assert!(
                    contains(&sols, root, 1e-6),
                    "{}: pose from q = {q:?}: the reference found {root:?}, the solver returned {:?}",
                    builtin.name,
                    sols.iter().map(|s| &s.joints).collect::<Vec<_>>()
                );
            }
        }
        println!("{}: reference found {reference_roots} roots", builtin.name);
    }
}

#[test]
fn generated_and_interpreted_robots_give_the_same_sets() {
    let opts = one_per_turn();
    for builtin in industrial() {
        let interpreted = builtin.interpreted();
        let mut rng = kinematics_tests::rng(0xa9ee ^ builtin.name.len() as u64);
        for _ in 0..200 {
            let q = draw(&mut rng);
            let pose = builtin.generated.fk_unchecked(&q);
            let a = solver::solve_all_with(builtin.generated, &pose, &opts).unwrap();
            let b = solver::solve_all_with(&interpreted, &pose, &opts).unwrap();
            assert_eq!(a.len(), b.len(), "{}: q = {q:?}", builtin.name);
            for s in &a {
                assert!(contains(&b, &s.joints, 1e-9), "{}: q = {q:?}", builtin.name);
            }
        }
    }
}

/// The generated `ik_all` (static plan, FK from the solver's own cosines and sines) returns
/// the same set as the trait-object driver, for every robot with a closed form.
#[test]
fn generated_ik_all_matches_the_driver() {
    macro_rules! check {
        ($($ty:ident),* $(,)?) => {$(
            let robot = &robots::$ty;
            let mut rng = kinematics_tests::rng(0x1a11 ^ stringify!($ty).len() as u64);
            for _ in 0..2000 {
                let q = draw(&mut rng);
                let pose = robot.fk_unchecked(&q);
                let fast = robots::$ty::ik_all(&pose).unwrap();
                let full = solver::solve_all_with(robot, &pose, &one_per_turn());
                let full = full.unwrap_or_default();
                assert_eq!(fast.len(), full.len(), "{}: q = {q:?}", stringify!($ty));
                for s in fast.as_slice() {
                    assert!(contains(&full, s, 1e-9), "{}: q = {q:?}", stringify!($ty));
                    let t = robot.fk_unchecked(s);
                    assert!((t - pose).abs().max() <= 1e-10, "{}: q = {q:?}", stringify!($ty));
                }
                if robot.det_unchecked(&q).abs() >= SINGULAR_DET {
                    assert!(
                        fast.as_slice().iter().any(|s| wrapped_distance(s, &q) < 1e-7),
                        "{}: q = {q:?}",
                        stringify!($ty)
                    );
                }
            }
        )*};
    }
    check!(
        Puma560,
        Ur5e,
        Ur3e,
        Ur10e,
        Ur16e,
        KukaKr6R900,
        AbbIrb2400,
        AbbIrb120,
        FanucLrmate200id,
        Tm5700,
    );
}
