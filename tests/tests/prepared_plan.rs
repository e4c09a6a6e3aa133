//! The interpreter's prepared closed-form solver (`DhRobot::ik_all`, `PreparedPlan`): it
//! returns what the trait-object driver returns, every answer closes the interpreter's own DH
//! FK to 1e-10, and it checks answers with the plan's product-of-exponentials form only when
//! that form reproduces the DH table (a table structured only to within the classification's
//! tolerance is checked with the DH FK instead).

use kinematics_tests::wrapped_distance;
use std::f64::consts::{FRAC_PI_2, PI};

use kinematics::ik::geometric_plan::PreparedPlan;
use kinematics::ik::limits::Representatives;
use kinematics::ik::solver::{self, SolveOptions, Strategy};
use kinematics::model::JointKind;
use kinematics::{DhRobot, Kinematics};
use rand::Rng;
use rand::rngs::StdRng;

fn one_per_turn() -> SolveOptions {
    SolveOptions {
        representatives: Representatives::OnePerTurn,
        ..SolveOptions::default()
    }
}

fn draw(rng: &mut StdRng) -> [f64; 6] {
    let mut q = [0.0; 6];
    for x in &mut q {
        *x = rng.random_range(-PI..PI);
    }
    if rng.random_bool(0.3) {
        let special = [0.0, FRAC_PI_2, -FRAC_PI_2, PI];
        q[rng.random_range(0..6)] = special[rng.random_range(0..4)];
    }
    q
}

/// Every answer closes the robot's DH FK to 1e-10 (largest entry of `T − T_target`).
fn assert_closes(robot: &DhRobot, pose: &nalgebra::Matrix4<f64>, sols: &[[f64; 6]], what: &str) {
    for s in sols {
        let err = (robot.fk_unchecked(s) - pose).abs().max();
        assert!(err <= 1e-10, "{what}: {s:?} misses FK by {err:e}");
    }
}

#[test]
fn the_prepared_solver_matches_the_driver_on_every_industrial_robot() {
    let mut covered = 0;
    for builtin in robots::BUILTIN {
        let m = builtin.generated.model();
        if m.joints.len() != 6
            || !m.joints.iter().all(|j| j.kind == JointKind::Revolute)
            || !matches!(
                solver::strategy(builtin.generated),
                Ok(Strategy::Geometric(_))
            )
        {
            continue;
        }
        covered += 1;
        let robot = builtin.interpreted();
        let mut rng = kinematics_tests::rng(0x5eed ^ builtin.name.len() as u64);
        for _ in 0..500 {
            let q = draw(&mut rng);
            let pose = robot.fk_unchecked(&q);
            let fast = robot.ik_all(&pose).unwrap();
            let full = solver::solve_all_with(&robot, &pose, &one_per_turn()).unwrap_or_default();
            assert_eq!(fast.len(), full.len(), "{}: q = {q:?}", builtin.name);
            for s in fast.as_slice() {
                assert!(
                    full.iter().any(|f| wrapped_distance(&f.joints, s) < 1e-9),
                    "{}: q = {q:?}",
                    builtin.name
                );
            }
            assert_closes(&robot, &pose, fast.as_slice(), builtin.name);
        }
    }
    assert!(covered >= 8, "only {covered} robots with a closed form");
}

#[test]
fn exact_tables_are_checked_with_their_form() {
    for builtin in [&robots::Puma560 as &dyn Kinematics, &robots::Ur5e] {
        let robot = DhRobot::from_model(builtin.model().clone());
        let plan = *robot.geometric_plan().expect("closed form");
        assert!(
            PreparedPlan::new(&robot, plan).form_is_exact(),
            "{}",
            builtin.name()
        );
    }
}

/// The PUMA 560 with its axes 5 and 6 apart by 1e-10 m: the classification still finds a
/// spherical wrist (tolerance 1e-9), so the form is not the table. The prepared plan must
/// notice and check with the DH FK (polishing the closed form's answers onto it).
#[test]
fn a_table_structured_to_tolerance_is_checked_with_its_dh_fk() {
    let source = robots::Puma560::TOML_SOURCE;
    let row5 = "label = \"5\"\nalpha = 90\na = 0\n";
    assert!(source.contains(row5), "the PUMA file changed");
    let perturbed = source.replace(row5, "label = \"5\"\nalpha = 90\na = 1e-10\n");
    let robot = DhRobot::from_toml(&perturbed, "puma560-perturbed.toml").unwrap();
    let plan = *robot
        .geometric_plan()
        .expect("still classified as a spherical wrist");
    assert!(!PreparedPlan::new(&robot, plan).form_is_exact());
    let mut rng = kinematics_tests::rng(0x9e7);
    let mut found = 0;
    for _ in 0..300 {
        let q = draw(&mut rng);
        let pose = robot.fk_unchecked(&q);
        let sols = robot.ik_all(&pose).unwrap();
        assert_closes(&robot, &pose, sols.as_slice(), "perturbed puma");
        if sols
            .as_slice()
            .iter()
            .any(|s| wrapped_distance(s, &q) < 1e-7)
        {
            found += 1;
        }
    }
    // Near-singular draws may lose their generating vector to the polish; almost all keep it.
    assert!(
        found >= 290,
        "generating configuration found in {found} of 300"
    );
}

#[test]
fn bad_poses_are_typed_errors() {
    let robot = DhRobot::from_model(robots::Ur5e.model().clone());
    let mut pose = robot.fk_unchecked(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
    pose[(0, 0)] = f64::NAN;
    assert!(matches!(
        robot.ik_all(&pose),
        Err(kinematics::ik::IkError::NonFinitePose { .. })
    ));
    let mut pose = robot.fk_unchecked(&[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
    pose[(0, 0)] += 1e-8;
    // Inside the general 1e-6 bound, outside the closed forms' 1e-9 per entry.
    assert!(matches!(
        robot.ik_all(&pose),
        Err(kinematics::ik::IkError::NotARotation { .. })
    ));
    assert!(matches!(
        robots::Ur5e::ik_all(&pose),
        Err(kinematics::ik::IkError::NotARotation { .. })
    ));
}
