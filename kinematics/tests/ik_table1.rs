//! Table 1 of Williams (1999) on random reachable poses, and the reference data's IK cases.
//!
//! Poses come from random joint vectors (arm joints uniform, prismatic `r` in [0.2, 1.5] m,
//! `θ4` uniform, `θ5`, `θ6` within ±50°) through the interpreter's forward kinematics, so the
//! generating configuration is a known solution; every returned solution is re-checked here
//! through the interpreter. Expected counts are the paper's Table 1 as confirmed by the ERRATA
//! (independent many-start solver): 4, 4, 4, 8 for Cartesian, Cylindrical I, Cylindrical II and
//! spherical with the DUJ wrist.
//!
//! 1000 poses per robot for the four robots where Table 1 holds (about 3 s each in a debug
//! build). The articulated distribution runs 150 poses, and 1000 in
//! `articulated_duj_iterative_counts_thousand` (about 20 s in debug, 0.4 s in release, the
//! profile the README's test command uses; `--nocapture` prints the distribution).

mod common;

use common::{max_diff, random_q, reference, robot};
use kinematics::ik::iterative::{self, BranchOutcome, IterativeOptions};
use kinematics::ik::solver::{SolveOptions, Strategy, solve_all, solve_all_with, strategy};
use kinematics::ik::{Method, Solution, rotation, rotation_angle_between, translation};
use kinematics::nalgebra::Matrix4;
use kinematics::{DhRobot, Kinematics};
use rand::SeedableRng;
use rand::rngs::StdRng;

/// FK closure through the interpreter, independent of the solution's own error fields.
fn assert_closes(robot: &DhRobot, pose: &Matrix4<f64>, s: &Solution) {
    let t = robot.fk(&s.joints).unwrap();
    let dp = (translation(&t) - translation(pose)).norm();
    let dr = rotation_angle_between(&rotation(&t), &rotation(pose));
    assert!(
        dp < 1e-9 && dr < 1e-9,
        "{}: FK error {dp:e} m, {dr:e} rad at {:?}",
        robot.name(),
        s.joints
    );
    assert!(s.joints.iter().all(|x| x.is_finite()));
}

fn distinct(robot: &DhRobot, sols: &[Solution]) -> usize {
    let mut reps: Vec<&Solution> = Vec::new();
    for s in sols {
        if !reps
            .iter()
            .any(|r| max_diff(robot, &r.joints, &s.joints) < 1e-6)
        {
            reps.push(s);
        }
    }
    reps.len()
}

fn table1(name: &str, expected: usize, poses: usize, seed: u64) {
    let robot = robot(name);
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..poses {
        let q = random_q(&robot, &mut rng, 50.0);
        let pose = robot.fk(&q).unwrap();
        let sols = solve_all(&robot, &pose).unwrap_or_else(|e| panic!("{name} {q:?}: {e}"));
        assert_eq!(sols.len(), expected, "{name}: {q:?} gave {:#?}", sols);
        assert_eq!(distinct(&robot, &sols), expected, "{name}: duplicates");
        for s in &sols {
            assert_closes(&robot, &pose, s);
        }
        let best = sols
            .iter()
            .map(|s| max_diff(&robot, &s.joints, &q))
            .fold(f64::INFINITY, f64::min);
        assert!(
            best < 1e-8,
            "{name}: generating configuration {q:?} not found (closest {best:e})"
        );
        // The iterative driver alone gives the same count (a cross-check of the closed forms
        // for Cartesian and Cylindrical II).
        let it = iterative::iterate(&robot, &pose, &IterativeOptions::default()).unwrap();
        assert!(
            it.traces
                .iter()
                .all(|t| t.outcome == BranchOutcome::Converged),
            "{name} {q:?}"
        );
        assert_eq!(
            distinct(&robot, &it.solutions()),
            expected,
            "{name} iterative {q:?}"
        );
    }
}

/// Poses per robot (issue 3 §7 asks for ≥ 1000); about 3 s per robot in a debug build.
const DEFAULT_POSES: usize = 1000;

#[test]
fn table1_cartesian_duj_4() {
    assert!(matches!(
        strategy(&robot("cartesian-duj")).unwrap(),
        Strategy::WholeClosedForm(_)
    ));
    table1("cartesian-duj", 4, DEFAULT_POSES, 1);
}

#[test]
fn table1_cylindrical1_duj_4() {
    assert_eq!(
        strategy(&robot("cylindrical1-duj")).unwrap(),
        Strategy::Iterative
    );
    table1("cylindrical1-duj", 4, DEFAULT_POSES, 2);
}

#[test]
fn table1_cylindrical2_duj_4() {
    table1("cylindrical2-duj", 4, DEFAULT_POSES, 3);
}

#[test]
fn table1_spherical_duj_8() {
    table1("spherical-duj", 8, DEFAULT_POSES, 4);
}

/// Articulated arm: Table 1's 16 is not universal (ERRATA: 4 to 24 real solutions). The
/// paper's pipeline (iterative method + numeric fallback, `complete: false`) is checked for
/// correctness — every solution closes FK, no duplicates, every one is in the complete
/// solver's set (an independent method) — and its count distribution is reported against the
/// complete solver's (the default `solve_all`), which must always contain the generating
/// configuration.
struct ArticulatedStats {
    iterative: Vec<usize>,
    complete: Vec<usize>,
    iterative_found_generating: usize,
    iterative_complete: usize,
    numeric_used: usize,
}

fn articulated_counts(poses: usize, seed: u64) -> ArticulatedStats {
    let robot = robot("articulated-duj");
    let mut rng = StdRng::seed_from_u64(seed);
    let paper = SolveOptions {
        complete: false,
        ..SolveOptions::default()
    };
    let mut st = ArticulatedStats {
        iterative: vec![0; 33],
        complete: vec![0; 33],
        iterative_found_generating: 0,
        iterative_complete: 0,
        numeric_used: 0,
    };
    for _ in 0..poses {
        let q = random_q(&robot, &mut rng, 50.0);
        let pose = robot.fk(&q).unwrap();
        let all = solve_all(&robot, &pose).unwrap_or_else(|e| panic!("{q:?}: {e}"));
        let sols = solve_all_with(&robot, &pose, &paper).unwrap_or_else(|e| panic!("{q:?}: {e}"));
        for set in [&all, &sols] {
            assert_eq!(distinct(&robot, set), set.len());
            for s in set.iter() {
                assert_closes(&robot, &pose, s);
            }
        }
        assert!(
            all.iter().any(|s| max_diff(&robot, &s.joints, &q) < 1e-8),
            "complete set misses the generating configuration {q:?}"
        );
        for s in &sols {
            assert!(
                all.iter()
                    .any(|c| max_diff(&robot, &c.joints, &s.joints) < 1e-6),
                "iterative solution {:?} not in the complete set at {q:?}",
                s.joints
            );
        }
        if sols.iter().any(|s| s.method == Method::Numeric) {
            st.numeric_used += 1;
        }
        if sols.iter().any(|s| max_diff(&robot, &s.joints, &q) < 1e-8) {
            st.iterative_found_generating += 1;
        }
        if sols.len() == all.len() {
            st.iterative_complete += 1;
        }
        st.iterative[sols.len().min(32)] += 1;
        st.complete[all.len().min(32)] += 1;
    }
    st
}

fn histogram(h: &[usize]) -> String {
    let parts: Vec<String> = h
        .iter()
        .enumerate()
        .filter(|(_, n)| **n > 0)
        .map(|(k, n)| format!("{k}: {n}"))
        .collect();
    format!("{{{}}}", parts.join(", "))
}

#[test]
fn articulated_duj_iterative_counts() {
    let poses = 150;
    let st = articulated_counts(poses, 5);
    println!(
        "articulated-duj, {poses} poses: iterative + fallback counts {}, complete solver counts {}; \
         iterative complete in {}, generating configuration found by iterative in {}, numeric fallback contributed in {}",
        histogram(&st.iterative),
        histogram(&st.complete),
        st.iterative_complete,
        st.iterative_found_generating,
        st.numeric_used
    );
    assert!(
        st.iterative_found_generating * 100 >= poses * 90,
        "generating configuration found in only {}/{poses}",
        st.iterative_found_generating
    );
    // Most poses have the full 16 (ERRATA: 65% by an independent solver).
    assert!(st.complete[16] * 2 >= poses, "{:?}", st.complete);
}

#[test]
fn articulated_duj_iterative_counts_thousand() {
    let st = articulated_counts(1000, 15);
    println!(
        "articulated-duj 1000 poses: iterative {}, complete {}, iterative complete in {}, generating found by iterative {}, numeric {}",
        histogram(&st.iterative),
        histogram(&st.complete),
        st.iterative_complete,
        st.iterative_found_generating,
        st.numeric_used
    );
    assert!(st.iterative_found_generating >= 900);
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Every solution listed in the reference data (independent many-start LM + reduced solvers)
/// is found, to 1e-6, and nothing else is returned.
#[test]
fn reference_ik_cases_found() {
    let data = reference();
    for (key, name) in [
        ("cartesian", "cartesian-duj"),
        ("cyl1", "cylindrical1-duj"),
        ("cyl2", "cylindrical2-duj"),
        ("spherical", "spherical-duj"),
        ("articulated", "articulated-duj"),
    ] {
        let robot = robot(name);
        for case in data["manipulators"][key]["ik_cases"].as_array().unwrap() {
            let rows = case["T_B_H"].as_array().unwrap();
            let mut pose = Matrix4::zeros();
            for (r, row) in rows.iter().enumerate() {
                for (c, x) in floats(row).into_iter().enumerate() {
                    pose[(r, c)] = x;
                }
            }
            let sols = solve_all(&robot, &pose).unwrap_or_else(|e| panic!("{name}: {e}"));
            let listed = case["solutions"].as_array().unwrap();
            for l in listed {
                let q = floats(&l["q"]);
                let best = sols
                    .iter()
                    .map(|s| max_diff(&robot, &s.joints, &q))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    best < 1e-6,
                    "{name}: reference solution {q:?} not found (closest {best:e})"
                );
            }
            assert_eq!(
                sols.len(),
                listed.len(),
                "{name}: {} found, {} listed",
                sols.len(),
                listed.len()
            );
            assert_eq!(case["n_solutions"].as_u64().unwrap() as usize, listed.len());
        }
    }
}
