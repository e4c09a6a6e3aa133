//! Issue 9's degenerate-angle check on the built-in robots that neither an `[ik]` section nor a
//! geometric closed form covers: the FANUC CRX-10iA (general 6R elimination, numeric search
//! added where not certified) and the bare DUJ wrists (three joints, Table A.1's closed form). The closed-form
//! robots have the same check in `industrial_ik.rs`, the `[ik]` robots in
//! `kinematics/tests/ik_degenerate_props.rs`.
//!
//! Per robot, configurations of which 30% have one or two joints at exactly 0, ±90° or 180°:
//! the pose is never reported unreachable, every solution closes FK to 1e-9, and, unless the
//! configuration is singular (where solutions may form a continuum), the count stays within
//! the robot's maximum and the generating configuration is returned (|det J| < 1e-9 for six joints; c5·c6 within 1e-6 of 0 for the DUJ wrist, its
//! only singularity). The default run draws 60 poses per robot; the ignored one 10,000
//! (`cargo test --release -p kinematics-tests --test degenerate_general -- --ignored
//! --nocapture`).

use std::f64::consts::{FRAC_PI_2, PI};

use kinematics::Kinematics;
use kinematics::ik::IkError;
use kinematics::ik::limits::Representatives;
use kinematics::ik::solver::{self, SolveOptions, Strategy};
use kinematics_tests::wrapped_distance;
use rand::Rng;

/// The robots, each with its most isolated solutions.
fn robots() -> Vec<(&'static robots::Builtin, usize)> {
    robots::BUILTIN
        .iter()
        .filter_map(|b| match solver::strategy(b.generated) {
            Ok(Strategy::General6r) => Some((b, 16)),
            Ok(Strategy::DujWristAlone) => Some((b, 4)),
            _ => None,
        })
        .collect()
}

fn draw(dof: usize, rng: &mut rand::rngs::StdRng) -> Vec<f64> {
    let mut q: Vec<f64> = (0..dof).map(|_| rng.random_range(-PI..PI)).collect();
    if rng.random_bool(0.3) {
        let special = [0.0, FRAC_PI_2, -FRAC_PI_2, PI];
        for _ in 0..rng.random_range(1..=2) {
            q[rng.random_range(0..dof)] = special[rng.random_range(0..4)];
        }
    }
    q
}

fn singular(robot: &dyn Kinematics, q: &[f64]) -> bool {
    if robot.dof() == 6 {
        robot.det_unchecked(q).abs() < 1e-9
    } else {
        // The DUJ wrist (θ4, θ5, θ6): singular only where c5 c6 = 0.
        (q[1].cos() * q[2].cos()).abs() < 1e-6
    }
}

fn run(poses: usize) {
    let opts = SolveOptions {
        representatives: Representatives::OnePerTurn,
        ..SolveOptions::default()
    };
    let list = robots();
    let names: Vec<&str> = list.iter().map(|(b, _)| b.name).collect();
    assert!(names.contains(&"fanuc-crx10ia"), "{names:?}");
    for (builtin, max) in list {
        let robot = builtin.generated;
        let mut rng = kinematics_tests::rng(0xde9e ^ builtin.name.len() as u64);
        let (mut missed, mut singular_poses, mut most) = (0, 0, 0);
        for _ in 0..poses {
            let q = draw(robot.dof(), &mut rng);
            let pose = robot.fk_unchecked(&q);
            let sols = match solver::solve_all_with(robot, &pose, &opts) {
                Ok(s) => s,
                Err(IkError::Singular(_)) if singular(robot, &q) => {
                    singular_poses += 1;
                    continue;
                }
                Err(e) => panic!("{}: q = {q:?}: {e}", builtin.name),
            };
            // At a singular configuration the solutions may form a continuum, of which the
            // numeric search returns points: the count bound holds for isolated solutions.
            if !singular(robot, &q) {
                most = most.max(sols.len());
                assert!(
                    sols.len() <= max,
                    "{}: q = {q:?}: {} solutions",
                    builtin.name,
                    sols.len()
                );
            }
            for s in &sols {
                assert!(
                    s.position_error <= 1e-9 && s.orientation_error <= 1e-9,
                    "{}: q = {q:?}: {s:?}",
                    builtin.name
                );
            }
            if singular(robot, &q) {
                singular_poses += 1;
            } else if !sols.iter().any(|s| wrapped_distance(&s.joints, &q) < 1e-6) {
                missed += 1;
                eprintln!("{}: generating q = {q:?} not returned", builtin.name);
            }
        }
        println!(
            "{}: {poses} poses, {singular_poses} singular, {missed} missed at regular configurations, at most {most} solutions",
            builtin.name
        );
        assert_eq!(missed, 0, "{}", builtin.name);
    }
}

#[test]
fn degenerate_angles_on_the_general_and_numeric_robots() {
    run(60);
}

#[test]
#[ignore = "10,000 poses per robot: minutes; the issue's measurement"]
fn degenerate_angles_10000_poses() {
    run(10_000);
}
