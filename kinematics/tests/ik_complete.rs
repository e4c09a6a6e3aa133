//! Completeness of `ik::complete` (all real solutions of the DUJ manipulators) against
//! independent references:
//! - the shared reference data `tests/data/paper-robots.json` (`ik_cases`: every real solution
//!   found by an independent 2000-start Levenberg–Marquardt plus reduced solvers);
//! - an independent many-start Levenberg–Marquardt on the full 6-equation system
//!   (`ik::numeric::many_start`), on random poses, poses with the wrist centre near the first
//!   joint axis and poses near the outer workspace boundary;
//! - the paper's closed forms (Eq. 8, Eqs. 9–10) for the Cartesian and Cylindrical II arms;
//! - the ERRATA's count distribution for the articulated arm.
//!
//! The default tests keep to a few seconds in the debug profile; the `#[ignore]`d ones run
//! the same checks on 1000 poses (`cargo test --release -p kinematics --test ik_complete --
//! --ignored --nocapture`).

mod common;

use std::collections::BTreeMap;

use common::{DUJ_ROBOTS, PAPER_ROBOTS, reference, robot, uniform_q};
use std::f64::consts::PI;

use kinematics::ik::complete::{self, BranchStatus, Reduction};
use kinematics::ik::iterative::{self, IterativeOptions};
use kinematics::ik::numeric::{self, NumericOptions, SplitMix64};
use kinematics::ik::{IkError, Method, Solution, closed_form};
use kinematics::nalgebra::Matrix4;
use kinematics::{DhRobot, Kinematics};

const WRIST_50: f64 = 50.0 * PI / 180.0;

fn dist(robot: &dyn Kinematics, a: &[f64], b: &[f64]) -> f64 {
    numeric::joint_distance(robot, a, b)
}

fn contains(robot: &dyn Kinematics, set: &[Solution], q: &[f64], tol: f64) -> bool {
    set.iter().any(|s| dist(robot, &s.joints, q) < tol)
}

/// FK error of `q` against `target`, measured here independently of `types::verify`.
fn fk_error(robot: &dyn Kinematics, q: &[f64], target: &Matrix4<f64>) -> f64 {
    let t = robot.fk(q).unwrap();
    (t - target).abs().max()
}

/// The checks every complete answer must pass: FK closes, distinct, the method recorded.
fn check_set(robot: &dyn Kinematics, set: &[Solution], target: &Matrix4<f64>) {
    for s in set {
        assert!(s.method == Method::Complete || s.method == Method::ClosedForm);
        let e = fk_error(robot, &s.joints, target);
        assert!(
            e < 1e-9,
            "{}: FK error {e} for {:?}",
            robot.name(),
            s.joints
        );
        assert!(s.position_error <= 1e-9 && s.orientation_error <= 1e-9);
    }
    for (i, a) in set.iter().enumerate() {
        for b in &set[i + 1..] {
            assert!(
                dist(robot, &a.joints, &b.joints) > 1e-6,
                "duplicate solution"
            );
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Match {
    Exact,
    NearSingular,
    None,
}

/// Whether `q` is one of `set`: within 1e-6 (wrapped), or after refining `q` by a tight
/// Newton polish, or — at a near-singular configuration (|det J| < 1e-4), where an FK
/// tolerance of 1e-10 pins the joints down only to about 1e-10 / σ_min — within 1e-4.
fn same_solution(
    robot: &dyn Kinematics,
    set: &[Solution],
    q: &[f64],
    target: &Matrix4<f64>,
) -> Match {
    if contains(robot, set, q, 1e-6) {
        return Match::Exact;
    }
    let tight = NumericOptions {
        position_tolerance: 1e-14,
        orientation_tolerance: 1e-14,
        max_iterations: 60,
        ..NumericOptions::default()
    };
    if let Ok(p) = numeric::solve(robot, target, q, &tight)
        && contains(robot, set, &p.joints, 1e-6)
    {
        return Match::Exact;
    }
    let near_singular = robot.det(q).map(|d| d.abs() < 1e-4).unwrap_or(false);
    if near_singular && contains(robot, set, q, 1e-4) {
        return Match::NearSingular;
    }
    Match::None
}

fn pose_of(v: &serde_json::Value) -> Matrix4<f64> {
    let mut pose = Matrix4::zeros();
    for i in 0..4 {
        for j in 0..4 {
            pose[(i, j)] = v[i][j].as_f64().unwrap();
        }
    }
    pose
}

#[test]
fn reference_ik_cases_are_matched_exactly() {
    let data = reference();
    for (key, name) in PAPER_ROBOTS {
        let r = robot(name);
        let cases = data["manipulators"][key]["ik_cases"].as_array().unwrap();
        assert!(!cases.is_empty());
        for case in cases {
            let pose = pose_of(&case["T_B_H"]);
            let res = complete::solve_all_detailed(&r, &pose).unwrap();
            assert!(res.certified, "{name}: not certified");
            check_set(&r, &res.solutions, &pose);
            let expected: Vec<Vec<f64>> = case["solutions"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| {
                    s["q"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap())
                        .collect()
                })
                .collect();
            assert_eq!(
                expected.len(),
                case["n_solutions"].as_u64().unwrap() as usize
            );
            for e in &expected {
                assert!(
                    contains(&r, &res.solutions, e, 1e-6),
                    "{name}: missing {e:?}"
                );
            }
            // No extra solutions: every one we return closes FK (checked above), and the
            // reference lists every real one, so the counts agree.
            assert_eq!(res.solutions.len(), expected.len(), "{name}: count");
            let generating: Vec<f64> = case["generating_q"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            assert!(contains(&r, &res.solutions, &generating, 1e-6));
        }
    }
}

/// Which pose family to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Family {
    /// Random joints, wrist θ5, θ6 within ±50°, prismatic `r` in [0.2, 1.2] m.
    Random,
    /// The forearm origin (wrist centre) within 0.05 m of the first joint axis.
    NearAxis,
    /// The articulated elbow within 0.03 rad of straight: the forearm origin within about
    /// 0.1 mm of the outer boundary, the hand up to L beyond it.
    NearBoundary,
}

/// A configuration of `robot` from `family` (reference joint order of the paper robots).
fn sample(name: &str, family: Family, rng: &mut SplitMix64) -> Vec<f64> {
    let wrist = |rng: &mut SplitMix64| {
        [
            rng.uniform(-PI, PI),
            rng.uniform(-WRIST_50, WRIST_50),
            rng.uniform(-WRIST_50, WRIST_50),
        ]
    };
    let arm: [f64; 3] = match (name, family) {
        ("cartesian-duj", _) => [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ],
        ("cylindrical1-duj" | "cylindrical2-duj", Family::NearAxis) => [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-PI, PI),
            rng.uniform(0.0, 0.05),
        ],
        ("cylindrical1-duj" | "cylindrical2-duj", _) => [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-PI, PI),
            rng.uniform(0.2, 1.2),
        ],
        ("spherical-duj", Family::NearAxis) => {
            // r cos φ <= 0.05.
            let r = rng.uniform(0.2, 1.2);
            let c = rng.uniform(-0.05, 0.05) / r;
            [
                rng.uniform(-PI, PI),
                c.acos() * if rng.next_f64() < 0.5 { 1.0 } else { -1.0 },
                r,
            ]
        }
        ("spherical-duj", _) => [
            rng.uniform(-PI, PI),
            rng.uniform(-PI, PI),
            rng.uniform(0.2, 1.2),
        ],
        ("articulated-duj", Family::NearAxis) => loop {
            // L1 + L2 c2 + L3 c23 = ρ with |ρ| <= 0.05.
            let t2 = rng.uniform(-PI, PI);
            let rho = rng.uniform(-0.05, 0.05);
            let c23 = (rho - 0.2 - t2.cos()) / 0.8;
            if c23.abs() <= 1.0 {
                let t23 = c23.acos() * if rng.next_f64() < 0.5 { 1.0 } else { -1.0 };
                break [rng.uniform(-PI, PI), t2, t23 - t2];
            }
        },
        ("articulated-duj", Family::NearBoundary) => [
            rng.uniform(-PI, PI),
            rng.uniform(-PI, PI),
            rng.uniform(-0.03, 0.03),
        ],
        ("articulated-duj", Family::Random) => [
            rng.uniform(-PI, PI),
            rng.uniform(-PI, PI),
            rng.uniform(-PI, PI),
        ],
        _ => panic!("no sampler for {name}"),
    };
    let w = wrist(rng);
    vec![arm[0], arm[1], arm[2], w[0], w[1], w[2]]
}

/// Tallies of one completeness run.
#[derive(Default, Debug)]
struct Tally {
    poses: usize,
    complete_solutions: usize,
    lm_solutions: usize,
    /// Solutions LM found that the complete solver did not (must stay 0).
    complete_missed: usize,
    /// Solutions the complete solver found that LM did not (LM is not complete).
    lm_missed: usize,
    uncertified: usize,
    /// LM solutions matched only to 1e-4 at a near-singular configuration (`|det J| < 1e-4`),
    /// where FK to 1e-10 fixes the joints only to about `1e-10 / σ_min`.
    near_singular_matches: usize,
    iterative_missed_poses: usize,
    iterative_missed_solutions: usize,
    iterative_found_nothing: usize,
    certificate_holds: usize,
}

fn completeness_run(name: &str, family: Family, poses: usize, starts: usize, seed: u64) -> Tally {
    let r = robot(name);
    let mut rng = SplitMix64::new(seed);
    let lm = NumericOptions {
        max_iterations: 40,
        ..NumericOptions::default()
    };
    let mut tally = Tally::default();
    for k in 0..poses {
        let q = sample(name, family, &mut rng);
        let t = r.fk(&q).unwrap();
        let res = complete::solve_all_detailed(&r, &t).unwrap();
        check_set(&r, &res.solutions, &t);
        assert!(
            contains(&r, &res.solutions, &q, 1e-6),
            "{name} {family:?}: the generating configuration {q:?} is missing"
        );
        tally.poses += 1;
        tally.complete_solutions += res.solutions.len();
        if !res.certified {
            tally.uncertified += 1;
        }
        let found = numeric::many_start(&r, &t, starts, seed ^ (k as u64 * 7919), &lm);
        tally.lm_solutions += found.len();
        for s in &found {
            match same_solution(&r, &res.solutions, &s.joints, &t) {
                Match::Exact => {}
                Match::NearSingular => tally.near_singular_matches += 1,
                Match::None => {
                    tally.complete_missed += 1;
                    eprintln!(
                        "{name} {family:?}: complete solver missed {:?} (pose from {q:?})",
                        s.joints
                    );
                }
            }
        }
        tally.lm_missed += res
            .solutions
            .iter()
            .filter(|s| same_solution(&r, &found, &s.joints, &t) == Match::None)
            .count();

        // The paper's iterative method (A's implementation) against the complete set.
        let it = iterative::iterate(&r, &t, &IterativeOptions::default())
            .unwrap()
            .solutions();
        for s in &it {
            assert!(fk_error(&r, &s.joints, &t) < 1e-9);
            assert!(
                same_solution(&r, &res.solutions, &s.joints, &t) != Match::None,
                "{name} {family:?}: iterative solution {:?} not in the complete set",
                s.joints
            );
        }
        let missed = res
            .solutions
            .iter()
            .filter(|s| same_solution(&r, &it, &s.joints, &t) == Match::None)
            .count();
        if missed > 0 {
            tally.iterative_missed_poses += 1;
            tally.iterative_missed_solutions += missed;
        }
        if it.is_empty() && !res.solutions.is_empty() {
            tally.iterative_found_nothing += 1;
        }
        // The certificate is sound: when it holds, the count is exact and the iterative
        // method found them all.
        let cert = complete::fast_path_certificate(&r, &t).unwrap();
        if cert.holds {
            tally.certificate_holds += 1;
            assert_eq!(
                cert.solutions,
                Some(res.solutions.len()),
                "{name} {family:?}: certificate count for q = {q:?}: {}",
                cert.reason
            );
            assert_eq!(
                missed, 0,
                "{name} {family:?}: certified, yet iterative missed"
            );
        }
    }
    eprintln!("{name} {family:?}: {tally:?}");
    assert_eq!(tally.complete_missed, 0, "{name} {family:?}: {tally:?}");
    tally
}

#[test]
fn complete_vs_many_start_random_poses() {
    for name in ["cylindrical1-duj", "spherical-duj", "articulated-duj"] {
        let t = completeness_run(name, Family::Random, 3, 80, 101);
        assert!(t.lm_solutions > 0);
    }
}

#[test]
fn complete_vs_many_start_near_first_axis() {
    for name in ["cylindrical1-duj", "spherical-duj", "articulated-duj"] {
        completeness_run(name, Family::NearAxis, 3, 80, 202);
    }
}

#[test]
fn complete_vs_many_start_near_outer_boundary() {
    completeness_run("articulated-duj", Family::NearBoundary, 6, 80, 303);
}

#[test]
fn cartesian_and_cylindrical2_match_their_closed_forms() {
    for (name, f) in [
        (
            "cartesian-duj",
            closed_form::cartesian_duj as fn(&dyn Kinematics, &Matrix4<f64>) -> _,
        ),
        ("cylindrical2-duj", closed_form::cylindrical2_duj),
    ] {
        let r = robot(name);
        let mut rng = SplitMix64::new(404);
        for _ in 0..40 {
            let q = sample(name, Family::Random, &mut rng);
            let t = r.fk(&q).unwrap();
            let res = complete::solve_all_detailed(&r, &t).unwrap();
            assert_eq!(res.reduction, Reduction::Explicit);
            check_set(&r, &res.solutions, &t);
            let closed: Vec<Solution> = f(&r, &t).unwrap();
            assert_eq!(
                res.solutions.len(),
                4,
                "{name}: Table 1 / ERRATA: 4 in every pose"
            );
            assert_eq!(closed.len(), 4);
            for s in &closed {
                assert!(contains(&r, &res.solutions, &s.joints, 1e-9), "{name}");
            }
            let cert = complete::fast_path_certificate(&r, &t).unwrap();
            assert!(cert.holds && cert.solutions == Some(4), "{name}: {cert:?}");
        }
        // And against many-start LM on a few poses.
        completeness_run(name, Family::Random, 2, 60, 405);
    }
}

#[test]
fn articulated_count_distribution_matches_errata() {
    // ERRATA, 1000 random articulated poses: 16 solutions in 65%, 12 in 14%, 8 in 12%,
    // 4 in 8%, 20 or 24 in 1.1%.
    let r = robot("articulated-duj");
    let mut rng = SplitMix64::new(505);
    let n = 240;
    let mut hist: BTreeMap<usize, usize> = BTreeMap::new();
    for _ in 0..n {
        let q = sample("articulated-duj", Family::Random, &mut rng);
        let t = r.fk(&q).unwrap();
        let res = complete::solve_all_detailed(&r, &t).unwrap();
        assert!(contains(&r, &res.solutions, &q, 1e-6));
        // Every arm root carries the two wrist twins, so the count is even.
        assert!(res.solutions.len().is_multiple_of(2), "{q:?}");
        *hist.entry(res.solutions.len()).or_default() += 1;
    }
    let share = |k: &[usize]| {
        k.iter()
            .map(|c| hist.get(c).copied().unwrap_or(0))
            .sum::<usize>() as f64
            / n as f64
    };
    eprintln!("articulated count distribution over {n} poses: {hist:?}");
    // Binomial standard error at n = 240 is about 3 points; allow about 3 of them.
    assert!((share(&[16]) - 0.65).abs() < 0.10, "{hist:?}");
    assert!((share(&[12]) - 0.14).abs() < 0.08, "{hist:?}");
    assert!((share(&[8]) - 0.12).abs() < 0.07, "{hist:?}");
    assert!((share(&[4]) - 0.08).abs() < 0.06, "{hist:?}");
    assert!(share(&[20, 24]) < 0.05, "{hist:?}");
    // Counts are multiples of 4 in every pose the ERRATA's independent check and this one
    // saw (a count of 18 here once exposed a missed near-singular root).
    let odd: usize = hist
        .iter()
        .filter(|(k, _)| ![4, 8, 12, 16, 20, 24].contains(k))
        .map(|(_, v)| v)
        .sum();
    assert_eq!(odd, 0, "{hist:?}");
}

#[test]
fn zero_offset_and_spherical_wrists_use_the_complete_closed_form() {
    for name in [
        "cartesian-duj-zero-offset",
        "cylindrical1-duj-zero-offset",
        "spherical-duj-zero-offset",
        "articulated-duj-zero-offset",
        "puma560",
    ] {
        let r = robot(name);
        let mut rng = SplitMix64::new(606);
        for _ in 0..5 {
            let q = uniform_q(&r, &mut rng, (0.2, 1.0), (-1.2, 1.2));
            let t = r.fk(&q).unwrap();
            let res = complete::solve_all_detailed(&r, &t).unwrap();
            assert_eq!(res.reduction, Reduction::Decoupled);
            check_set(&r, &res.solutions, &t);
            assert!(contains(&r, &res.solutions, &q, 1e-6), "{name}");
            if name == "puma560" {
                // Craig §4.7: 8 solutions for a generic reachable PUMA pose.
                assert_eq!(res.solutions.len(), 8);
            }
            let cert = complete::fast_path_certificate(&r, &t).unwrap();
            assert!(cert.holds && cert.solutions.is_none());
        }
    }
}

#[test]
fn certificate_fails_where_the_iteration_is_not_provably_complete() {
    let r = robot("articulated-duj");
    // Wrist centre 1 cm from the first axis.
    let q = [0.3, 1.2, 0.0, 0.1, 0.2, 0.3];
    let c23 = (0.01 - 0.2 - 1.2f64.cos()) / 0.8;
    let q = [q[0], q[1], c23.acos() - q[1], q[3], q[4], q[5]];
    let t = r.fk(&q).unwrap();
    let cert = complete::fast_path_certificate(&r, &t).unwrap();
    assert!(!cert.holds, "{cert:?}");
    assert!(cert.branches.contains(&BranchStatus::Inconclusive));
    // A typical mid-workspace pose is certified, with the ERRATA's typical count.
    let q = [0.4, 0.3, 1.6, 0.3, 0.2, -0.1];
    let t = r.fk(&q).unwrap();
    let cert = complete::fast_path_certificate(&r, &t).unwrap();
    let res = complete::solve_all(&r, &t).unwrap();
    assert!(cert.holds, "{cert:?}");
    assert_eq!(cert.solutions, Some(res.len()));
}

#[test]
fn unreachable_and_bad_input_are_typed_errors() {
    let r = robot("articulated-duj");
    // Far beyond the reach L1 + L2 + L3 + L = 2.041 m.
    let mut t = Matrix4::identity();
    t[(0, 3)] = 3.0;
    match complete::solve_all(&r, &t) {
        // The message is Display text (issue 9: it printed `Polynomial { degree: 4 }`).
        Err(e @ IkError::Unreachable { .. }) => {
            let msg = e.to_string();
            assert!(
                msg.contains("complete solver (") && msg.contains(", certified)"),
                "{msg}"
            );
            assert!(!msg.contains('{'), "{msg}");
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    let detailed = complete::solve_all_detailed(&r, &t).unwrap();
    assert!(detailed.solutions.is_empty() && detailed.certified);

    let mut nan = Matrix4::identity();
    nan[(2, 3)] = f64::NAN;
    assert!(matches!(
        complete::solve_all(&r, &nan),
        Err(IkError::NonFinitePose { .. })
    ));
    let mut skew = Matrix4::identity();
    skew[(0, 1)] = 0.1;
    assert!(matches!(
        complete::solve_all(&r, &skew),
        Err(IkError::NotARotation { .. })
    ));
    assert!(matches!(
        complete::fast_path_certificate(&r, &skew),
        Err(IkError::NotARotation { .. })
    ));
    // No [ik] section: the complete solver does not apply.
    let ur5e = robot("ur5e");
    let t = ur5e.fk(&[0.1; 6]).unwrap();
    assert!(matches!(
        complete::solve_all(&ur5e, &t),
        Err(IkError::Unsupported(_))
    ));
}

#[test]
fn base_and_tool_transforms_are_handled() {
    let path = format!(
        "{}/../robots/toml/articulated-duj.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).unwrap();
    let text = text.replace(
        "[ik]",
        "[base]\nxyz = [0.3, -0.2, 0.5]\nrpy = [10, -20, 30]\n\n[tool]\nxyz = [0.0, 0.05, 0.12]\nrpy = [0, 15, 0]\n\n[ik]",
    );
    let r = DhRobot::from_toml(&text, "articulated-duj-base-tool.toml").unwrap();
    assert!(r.model().base.is_some() && r.model().tool.is_some());
    let mut rng = SplitMix64::new(707);
    for _ in 0..4 {
        let q = sample("articulated-duj", Family::Random, &mut rng);
        let t = r.fk(&q).unwrap();
        let res = complete::solve_all_detailed(&r, &t).unwrap();
        check_set(&r, &res.solutions, &t);
        assert!(contains(&r, &res.solutions, &q, 1e-6));
        let found = numeric::many_start(&r, &t, 60, 9, &NumericOptions::default());
        for s in &found {
            assert!(
                contains(&r, &res.solutions, &s.joints, 1e-6),
                "missed {:?}",
                s.joints
            );
        }
    }
}

fn big_run(name: &str, families: &[Family]) {
    for &family in families {
        let t = completeness_run(name, family, 1000, 300, 808);
        eprintln!(
            "SUMMARY {name} {family:?}: poses {}, complete {} solutions, LM {} (LM missed {}), complete missed {} (near-singular matches {}), uncertified {}, iterative missed ≥1 in {} poses ({} solutions), found nothing in {}, certificate held in {}",
            t.poses,
            t.complete_solutions,
            t.lm_solutions,
            t.lm_missed,
            t.complete_missed,
            t.near_singular_matches,
            t.uncertified,
            t.iterative_missed_poses,
            t.iterative_missed_solutions,
            t.iterative_found_nothing,
            t.certificate_holds
        );
    }
}

/// The full-size version for Cylindrical I: 1000 poses per family, 300 LM starts each (run in
/// release with `--ignored`).
#[test]
#[ignore]
fn complete_vs_many_start_1000_poses_cylindrical1() {
    big_run("cylindrical1-duj", &[Family::Random, Family::NearAxis]);
}

/// The full-size version for the spherical arm (see above).
#[test]
#[ignore]
fn complete_vs_many_start_1000_poses_spherical() {
    big_run("spherical-duj", &[Family::Random, Family::NearAxis]);
}

/// The full-size version for the articulated arm (see above).
#[test]
#[ignore]
fn complete_vs_many_start_1000_poses_articulated() {
    big_run(
        "articulated-duj",
        &[Family::Random, Family::NearAxis, Family::NearBoundary],
    );
}

/// Count distribution and timing of the complete solver over 1000 articulated poses.
#[test]
#[ignore]
fn articulated_count_distribution_1000_poses() {
    let r = robot("articulated-duj");
    let mut rng = SplitMix64::new(909);
    let mut hist: BTreeMap<usize, usize> = BTreeMap::new();
    let mut times = Vec::new();
    let mut uncertified = 0;
    for _ in 0..1000 {
        let q = sample("articulated-duj", Family::Random, &mut rng);
        let t = r.fk(&q).unwrap();
        let t0 = std::time::Instant::now();
        let res = complete::solve_all_detailed(&r, &t).unwrap();
        times.push(t0.elapsed().as_secs_f64() * 1e6);
        uncertified += usize::from(!res.certified);
        *hist.entry(res.solutions.len()).or_default() += 1;
    }
    times.sort_by(f64::total_cmp);
    eprintln!(
        "SUMMARY articulated counts {hist:?}, uncertified {uncertified}; solve time median {:.0} µs, p99 {:.0} µs, max {:.0} µs",
        times[500], times[990], times[999]
    );
}

/// Release-mode timing of the complete solver and the certificate, 1000 random poses per robot.
#[test]
#[ignore]
fn complete_solver_timings() {
    for name in DUJ_ROBOTS {
        let r = robot(name);
        let prepared = complete::CompleteSolver::new(&r).unwrap();
        let mut rng = SplitMix64::new(1001);
        let mut solve = Vec::new();
        let mut cert = Vec::new();
        let mut holds = 0;
        for _ in 0..1000 {
            let q = sample(name, Family::Random, &mut rng);
            let t = r.fk(&q).unwrap();
            let t0 = std::time::Instant::now();
            let res = prepared.solve(&t).unwrap();
            solve.push(t0.elapsed().as_secs_f64() * 1e6);
            std::hint::black_box(&res);
            let t0 = std::time::Instant::now();
            let c = prepared.certificate(&t).unwrap();
            cert.push(t0.elapsed().as_secs_f64() * 1e6);
            holds += usize::from(c.holds);
        }
        solve.sort_by(f64::total_cmp);
        cert.sort_by(f64::total_cmp);
        eprintln!(
            "SUMMARY timing {name} (prepared CompleteSolver, DhRobot interpreter): complete median {:.1} µs, p99 {:.1} µs, max {:.1} µs; certificate median {:.2} µs, holds in {holds}/1000",
            solve[500], solve[990], solve[999], cert[500]
        );
    }
}

/// The complete solver with its a-priori ψ bounds and chart-2 skip (`CompleteSolver::solve`)
/// against the same subdivision over the whole domain (`solve_full_domain`): the same
/// solutions on every pose, and certified wherever the full-domain run is. Poses: all joints
/// uniform, the three families above, and poses with joints at exactly 0, ±90° or 180°.
fn restricted_vs_full_domain(poses_per_family: usize) {
    let robot = robot("articulated-duj");
    let solver = complete::CompleteSolver::new(&robot).unwrap();
    let mut rng = SplitMix64::new(4242);
    let special = [0.0, PI / 2.0, -PI / 2.0, PI];
    let (mut boxes_restricted, mut boxes_full, mut poses) = (0, 0, 0);
    let (mut max_restricted, mut max_full) = (0, 0);
    let mut worst = (0.0, Vec::new(), 0, 0);
    for family in 0..5 {
        for _ in 0..poses_per_family {
            let q = match family {
                0 => uniform_q(&robot, &mut rng, (0.2, 1.2), (-PI, PI)),
                1 => sample("articulated-duj", Family::Random, &mut rng),
                2 => sample("articulated-duj", Family::NearAxis, &mut rng),
                3 => sample("articulated-duj", Family::NearBoundary, &mut rng),
                _ => {
                    let mut q = uniform_q(&robot, &mut rng, (0.2, 1.2), (-PI, PI));
                    for _ in 0..2 {
                        let j = (rng.next_f64() * 6.0) as usize % 6;
                        q[j] = special[(rng.next_f64() * 4.0) as usize % 4];
                    }
                    q
                }
            };
            let t = robot.fk(&q).unwrap();
            let a = solver.solve(&t).unwrap();
            let b = solver.solve_full_domain(&t).unwrap();
            poses += 1;
            boxes_restricted += a.boxes;
            boxes_full += b.boxes;
            max_restricted = max_restricted.max(a.boxes);
            max_full = max_full.max(b.boxes);
            let ratio = a.boxes as f64 / b.boxes.max(1) as f64;
            if a.boxes > 1000 && ratio > worst.0 {
                worst = (ratio, q.clone(), a.boxes, b.boxes);
            }
            assert!(
                a.certified || !b.certified,
                "restricted not certified at {q:?}"
            );
            assert_eq!(
                a.solutions.len(),
                b.solutions.len(),
                "family {family}, q = {q:?}:\n{:?}\n{:?}",
                a.solutions,
                b.solutions
            );
            for s in &b.solutions {
                assert!(
                    contains(&robot, &a.solutions, &s.joints, 1e-7),
                    "family {family}, q = {q:?}: restricted misses {:?}",
                    s.joints
                );
            }
        }
    }
    eprintln!(
        "restricted vs full domain: {poses} poses, boxes {boxes_restricted} vs {boxes_full}, largest {max_restricted} vs {max_full}; worst ratio above 1000 boxes {worst:?}"
    );
    assert!(boxes_restricted < boxes_full);
}

#[test]
fn restricted_domain_agrees_with_full_domain() {
    restricted_vs_full_domain(20);
}

#[test]
#[ignore = "1,000 poses: run in release"]
fn restricted_domain_agrees_with_full_domain_1000_poses() {
    restricted_vs_full_domain(200);
}

/// Home-like poses of the articulated offset-DUJ arm are singular configurations (the arm
/// stretched with the wrist at `c5 c6 = 0`: q = 0, q2 = 30°, q2 = 90°; the flipped wrist
/// q5 = 90°; `det J` = 0 at the generating configuration, checked here), where the generating
/// configuration is a multiple root that no interval box around it can certify. The
/// complete solver must return it (and its wrist twin), decide every box outside small
/// regions around such roots — no cap hit, no undecided box (before the regions three of
/// the four poses hit the 20,000-box cap and the fourth left 9,720 boxes undecided) —, and
/// say why the answer is not certified. Every solution an independent 400-start Levenberg–Marquardt search converges
/// to is one of the returned ones (loosely: at a singular configuration an FK tolerance pins
/// the joints down only loosely, see below).
#[test]
fn singular_home_poses_are_decided_outside_small_regions() {
    let robot = robot("articulated-duj");
    let solver = complete::CompleteSolver::new(&robot).unwrap();
    let deg = PI / 180.0;
    let poses = [
        [0.0; 6],
        [0.0, 30.0 * deg, 0.0, 0.0, 0.0, 0.0],
        [0.0, 90.0 * deg, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 90.0 * deg, 0.0],
    ];
    for q in poses {
        let det = robot.det(&q).unwrap();
        assert!(det.abs() < 1e-9, "{q:?} is not singular: det J = {det}");
        let target = robot.fk(&q).unwrap();
        let answer = solver.solve(&target).unwrap();
        check_set(&robot, &answer.solutions, &target);
        assert!(
            contains(&robot, &answer.solutions, &q, 1e-6),
            "{q:?}: generating configuration missing from {:?}",
            answer
                .solutions
                .iter()
                .map(|s| &s.joints)
                .collect::<Vec<_>>()
        );
        assert!(answer.solutions.len() >= 2, "{q:?}: its wrist twin missing");
        assert!(
            !answer.capped && answer.unresolved_boxes == 0,
            "{q:?}: cap {} / {} undecided boxes after {} boxes",
            answer.capped,
            answer.unresolved_boxes,
            answer.boxes
        );
        assert!(answer.singular_regions >= 1 && !answer.certified);
        assert!(answer.singular_radius <= complete::SINGULAR_RADIUS_MAX);
        let completeness = answer.completeness();
        assert_eq!(completeness.reasons.len(), 1, "{:?}", completeness.reasons);
        assert!(
            completeness.reasons[0].contains("Jacobian is singular"),
            "{:?}",
            completeness.reasons
        );
        // Within 2e-3: at q5 = 90° the root is of higher order (the residual grows like the
        // cube of the distance along the flat direction), so points with an FK error below
        // LM's 1e-10 spread about (1e-10)^(1/3) ≈ 5e-4 rad along it.
        for s in numeric::many_start(&robot, &target, 400, 17, &NumericOptions::default()) {
            assert!(
                same_solution(&robot, &answer.solutions, &s.joints, &target) != Match::None
                    || contains(&robot, &answer.solutions, &s.joints, 2e-3),
                "{q:?}: the numeric search found {:?}, not returned",
                s.joints
            );
        }
    }
}

/// Poses within 1e-9 and 1e-11 rad of the home-like singular poses (the arm stretched with
/// the offset along it): every answer of the driver holds the generating configuration, and
/// a certified one every solution an independent 300-start Levenberg–Marquardt search finds.
/// Before the reach range of the a-priori ψ bounds and of the fast-path certificate was
/// widened beyond rounding, `D₀ − L` exceeding `L2 + L3` by a rounding error left no box at
/// nine of these poses, and the answer was "certified" with no solution.
#[test]
fn poses_next_to_home_poses_keep_their_solutions() {
    use kinematics::ik::solver::{self, SolveOptions};
    let robot = robot("articulated-duj");
    let deg = PI / 180.0;
    let homes = [
        [0.0; 6],
        [0.0, 30.0 * deg, 0.0, 0.0, 0.0, 0.0],
        [0.0, 90.0 * deg, 0.0, 0.0, 0.0, 0.0],
    ];
    let mut rng = SplitMix64::new(23);
    for delta in [1e-9, 1e-11] {
        for home in homes {
            for _ in 0..3 {
                let q: Vec<f64> = home
                    .iter()
                    .map(|x| x + delta * (2.0 * rng.next_f64() - 1.0))
                    .collect();
                let target = robot.fk(&q).unwrap();
                let (found, complete) =
                    solver::solve_all_with_completeness(&robot, &target, &SolveOptions::default())
                        .unwrap_or_else(|e| panic!("{q:?}: {e}"));
                assert!(
                    contains(&robot, &found, &q, 1e-4),
                    "{q:?}: generating configuration missing ({complete:?})"
                );
                if complete.certified {
                    for s in
                        numeric::many_start(&robot, &target, 300, 3, &NumericOptions::default())
                    {
                        assert_ne!(
                            same_solution(&robot, &found, &s.joints, &target),
                            Match::None,
                            "{q:?}: certified, but LM found {:?}",
                            s.joints
                        );
                    }
                }
            }
        }
    }
}

/// With `ŷ` vertical the subdivision's chart 2 is off, and a solution on the τ = 0 family
/// there has a vertical forearm that chart 1 cannot reach either: such poses (q3 = ±90° with
/// q5 = 90°, the other joints 0 or θ1 = 0.3) lost their generating configuration, a regular
/// one (`det J` ≈ 0.1, checked), before the family was solved explicitly. (Since the
/// vertical-ŷ reduction, such answers are also certified: see
/// `vertical_hand_axis_poses_are_certified_and_complete`.)
#[test]
fn vertical_hand_axis_keeps_the_vertical_forearm_solutions() {
    let robot = robot("articulated-duj");
    let solver = complete::CompleteSolver::new(&robot).unwrap();
    let deg = PI / 180.0;
    for q in [
        [0.0, 0.0, -90.0 * deg, 0.0, 90.0 * deg, 0.0],
        [0.3, 0.0, -90.0 * deg, 0.0, 90.0 * deg, 0.0],
        [0.0, 0.0, 90.0 * deg, 0.0, 90.0 * deg, 0.0],
    ] {
        assert!(robot.det(&q).unwrap().abs() > 1e-3, "{q:?} is singular");
        let target = robot.fk(&q).unwrap();
        let answer = solver.solve(&target).unwrap();
        check_set(&robot, &answer.solutions, &target);
        assert!(
            contains(&robot, &answer.solutions, &q, 1e-6),
            "{q:?}: generating configuration missing ({} solutions, certified {})",
            answer.solutions.len(),
            answer.certified
        );
    }
}

/// Replaces `target`'s rotation: x horizontal at `azimuth`, y tilted by `tilt` from the
/// vertical `(0, 0, up)` towards `x × (0, 0, up)`, z = x × y (exact zeros in `ŷ_h` at tilt 0).
fn with_hand_axes(target: &mut Matrix4<f64>, azimuth: f64, up: f64, tilt: f64) {
    let (sa, ca) = azimuth.sin_cos();
    let (st, ct) = tilt.sin_cos();
    let x = [ca, sa, 0.0];
    let side = [sa * up, -ca * up, 0.0];
    let y = [st * side[0], st * side[1], ct * up];
    let z = [
        x[1] * y[2] - x[2] * y[1],
        x[2] * y[0] - x[0] * y[2],
        x[0] * y[1] - x[1] * y[0],
    ];
    for r in 0..3 {
        target[(r, 0)] = x[r];
        target[(r, 1)] = y[r];
        target[(r, 2)] = z[r];
    }
}

/// Every solution a 200-start LM search (seeded by `seed`) finds for `target` is in `set`;
/// returns how many it found.
fn lm_solutions_are_in(
    robot: &dyn Kinematics,
    set: &[Solution],
    target: &Matrix4<f64>,
    seed: u64,
    what: &str,
) -> usize {
    let lm = NumericOptions {
        max_iterations: 40,
        ..NumericOptions::default()
    };
    let found = numeric::many_start(robot, target, 200, seed, &lm);
    for s in &found {
        assert_ne!(
            same_solution(robot, set, &s.joints, target),
            Match::None,
            "{what}: LM found {:?}, not in the answer ({} solutions)",
            s.joints,
            set.len()
        );
    }
    found.len()
}

/// The hand's y axis exactly vertical (`ŷ = ±z`, the pose's other axes at a random azimuth,
/// the position of a random configuration's): the common pose of tasks written in world
/// axes, where the θ1 polynomial degenerates and the subdivision's second chart is off.
/// The answer must come from the vertical-ŷ reduction, be certified (bar a degenerate
/// pose), contain every solution a 200-start LM search finds, and contain the subdivision's
/// set — equal to it where the subdivision certifies (independent references: neither uses
/// the reduction). Before it, a quarter of such poses hit the subdivision's box cap (22 ms,
/// not certified) and some lost solutions.
#[test]
fn vertical_hand_axis_poses_are_certified_and_complete() {
    let robot = robot("articulated-duj");
    let solver = complete::CompleteSolver::new(&robot).unwrap();
    let mut rng = SplitMix64::new(31);
    let (mut certified, mut equal_to_subdivision, mut total, mut lm_found) = (0, 0, 0, 0);
    let poses = 24;
    for k in 0..poses {
        let q = uniform_q(&robot, &mut rng, (0.0, 0.0), (-PI, PI));
        let mut target = robot.fk(&q).unwrap();
        let azimuth = rng.uniform(-PI, PI);
        let up = if k % 2 == 0 { 1.0 } else { -1.0 };
        with_hand_axes(&mut target, azimuth, up, 0.0);
        let answer = solver.solve(&target).unwrap();
        assert_eq!(
            answer.reduction,
            Reduction::VerticalHand { degree: 2 },
            "pose {k}: {:?}",
            answer.polynomial_gave_up
        );
        check_set(&robot, &answer.solutions, &target);
        if answer.certified {
            certified += 1;
        } else {
            eprintln!("pose {k}: {:?}", answer.completeness().reasons);
        }
        total += answer.solutions.len();
        let sub = solver.solve_subdivision(&target).unwrap();
        for s in &sub.solutions {
            assert_ne!(
                same_solution(&robot, &answer.solutions, &s.joints, &target),
                Match::None,
                "pose {k}: the subdivision's {:?} is missing",
                s.joints
            );
        }
        if sub.certified {
            assert_eq!(sub.solutions.len(), answer.solutions.len(), "pose {k}");
            equal_to_subdivision += 1;
        }
        lm_found += lm_solutions_are_in(
            &robot,
            &answer.solutions,
            &target,
            77 + k as u64,
            &format!("pose {k}"),
        );
    }
    eprintln!(
        "vertical ŷ: {poses} poses, {certified} certified, {total} solutions, {lm_found} LM solutions, {equal_to_subdivision} equal to a certified subdivision"
    );
    assert!(certified >= poses - 2, "{certified} of {poses} certified");
    assert!(total > 5 * poses, "{total} solutions");
}

/// The hand's y axis tilted from the vertical by 1e-12, 1e-6 and 1e-4 rad (the tilt of a
/// calibrated tool frame on a task in world axes), `P` farther than `L` from the first axis,
/// and at 1e-12 and 1e-6 also within `L` of it: the subdivision with its band chart around
/// the vertical forearm must certify (bar one pose per case), and hold every solution a
/// 200-start LM search finds. Before the band chart, chart 2 shrank to `tan(tilt/2)` and up
/// to a quarter of such poses hit the box cap (22 ms, not certified).
#[test]
fn nearly_vertical_hand_axis_poses_are_certified_by_the_band_chart() {
    let robot = robot("articulated-duj");
    let solver = complete::CompleteSolver::new(&robot).unwrap();
    let mut rng = SplitMix64::new(47);
    // (tilt, poses with P within L = 0.041 m of the first axis, count)
    let cases = [
        (1e-12_f64, false, 12),
        (1e-6, false, 12),
        (1e-4, false, 12),
        (1e-12, true, 6),
        (1e-6, true, 6),
    ];
    for (tilt, near_axis, count) in cases {
        let (mut poses, mut certified, mut total) = (0, 0, 0);
        while poses < count {
            let q = uniform_q(&robot, &mut rng, (0.0, 0.0), (-PI, PI));
            let mut target = robot.fk(&q).unwrap();
            let rho = target[(0, 3)].hypot(target[(1, 3)]);
            if (near_axis && rho >= 0.041) || (!near_axis && rho < 0.05) {
                continue;
            }
            let azimuth = rng.uniform(-PI, PI);
            let up = if poses % 2 == 0 { 1.0 } else { -1.0 };
            with_hand_axes(&mut target, azimuth, up, tilt);
            poses += 1;
            let answer = solver.solve(&target).unwrap();
            check_set(&robot, &answer.solutions, &target);
            if answer.certified {
                certified += 1;
            } else {
                eprintln!("tilt {tilt:e}: {:?}", answer.completeness().reasons);
            }
            total += answer.solutions.len();
            lm_solutions_are_in(
                &robot,
                &answer.solutions,
                &target,
                91 + poses as u64,
                &format!("tilt {tilt:e}"),
            );
        }
        eprintln!(
            "tilt {tilt:e}, near the axis {near_axis}: {poses} poses, {certified} certified, {total} solutions"
        );
        assert!(
            certified >= poses - 1,
            "tilt {tilt:e}: {certified} of {poses}"
        );
    }
}
