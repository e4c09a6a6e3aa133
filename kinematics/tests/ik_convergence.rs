//! Fig. 4 of Williams (1999): convergence of the iterative method, and what the Newton tail
//! buys.
//!
//! Claims checked (paper Section 3.2 and ERRATA "Iterative method"): CPE after the first
//! iteration is `L` = 41 mm for every pose; on typical poses CPE falls by at least 10× per
//! iteration and two iterations reach 1 mm; over random poses the median per-iteration ratio
//! is ≤ 0.1 (ERRATA: 0.02–0.04); the orientation error stays at round-off in every iteration.
//! Distributions are printed (`--nocapture`).

mod common;

use common::{DUJ_ROBOTS, random_q, robot};
use kinematics::Kinematics;
use kinematics::ik::iterative::{BranchOutcome, BranchTrace, IterativeOptions, iterate};
use kinematics::ik::solver::{converge, solve_all};
use kinematics::ik::wrist::OffsetClass;
use kinematics::ik::{rotation, rotation_angle_between, translation};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const L: f64 = 0.041;

fn quantile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Per-iteration ratios of a trace, while CPE is above round-off.
fn ratios(t: &BranchTrace) -> Vec<f64> {
    t.cpe
        .windows(2)
        .filter(|w| w[1] > 1e-12)
        .map(|w| w[1] / w[0])
        .collect()
}

fn iterations_to(t: &BranchTrace, level: f64) -> Option<usize> {
    t.cpe.iter().position(|&c| c < level).map(|k| k + 1)
}

#[test]
fn first_iteration_cpe_is_l_and_median_ratio_below_a_tenth() {
    for (k, name) in DUJ_ROBOTS.iter().enumerate() {
        let robot = robot(name);
        let mut rng = StdRng::seed_from_u64(40 + k as u64);
        let mut all_ratios = Vec::new();
        let mut to_1mm = Vec::new();
        let mut to_tol = Vec::new();
        let (mut runs, mut converged) = (0, 0);
        let mut worst_orientation: f64 = 0.0;
        for _ in 0..100 {
            let q = random_q(&robot, &mut rng, 50.0);
            let pose = robot.fk(&q).unwrap();
            for t in converge(&robot, &pose).unwrap() {
                runs += 1;
                if let Some(&first) = t.cpe.first() {
                    assert!(
                        (first - L).abs() < 1e-12,
                        "{name}: first CPE {first} at {q:?}"
                    );
                }
                assert!(t.cpe.iter().all(|c| c.is_finite()));
                assert_eq!(t.orientation_error.len(), t.cpe.len());
                worst_orientation = t
                    .orientation_error
                    .iter()
                    .fold(worst_orientation, |m, &e| m.max(e));
                if t.outcome == BranchOutcome::Converged {
                    converged += 1;
                    all_ratios.extend(ratios(&t));
                    to_1mm.push(iterations_to(&t, 1e-3).unwrap() as f64);
                    to_tol.push(t.iterations() as f64);
                }
            }
        }
        let median = quantile(&mut all_ratios, 0.5);
        let two_iter = to_1mm.iter().filter(|&&n| n <= 2.0).count();
        println!(
            "{name}: {converged}/{runs} runs converged; CPE ratio p10 {:.4} median {median:.4} p90 {:.4} max {:.4}; \
             to 1 mm in <= 2 iterations: {:.0}% (median {}, max {}); to 1e-10 m: median {}, p90 {}, max {}; \
             max orientation error {worst_orientation:.1e} rad",
            quantile(&mut all_ratios, 0.1),
            quantile(&mut all_ratios, 0.9),
            quantile(&mut all_ratios, 1.0),
            100.0 * two_iter as f64 / to_1mm.len() as f64,
            quantile(&mut to_1mm, 0.5),
            quantile(&mut to_1mm, 1.0),
            quantile(&mut to_tol, 0.5),
            quantile(&mut to_tol, 0.9),
            quantile(&mut to_tol, 1.0),
        );
        if all_ratios.is_empty() {
            // Cartesian: B_F_R is constant, so the second iteration is exact (Eq. 8).
            assert!(to_tol.iter().all(|&n| n <= 2.0), "{name}: {to_tol:?}");
        } else {
            assert!(median <= 0.1, "{name}: median ratio {median}");
        }
        assert!(
            worst_orientation < 1e-12,
            "{name}: orientation error {worst_orientation}"
        );
        assert!(
            converged * 10 >= runs * 7,
            "{name}: only {converged}/{runs} converged"
        );
    }
}

/// Poses like the paper's figure: moment arm about a metre, wrist inside ±50°.
#[test]
fn typical_pose_gains_an_order_of_magnitude_per_iteration() {
    for (name, q) in [
        ("cylindrical1-duj", [0.3, 0.7, 1.0, 0.4, 0.3, -0.2]),
        ("cylindrical2-duj", [0.3, 0.7, 1.0, 0.4, 0.3, -0.2]),
        ("spherical-duj", [0.7, 0.4, 1.0, -0.6, 0.35, 0.25]),
        ("articulated-duj", [0.3, 0.2, -1.2, 0.9, -0.3, 0.4]),
    ] {
        let robot = robot(name);
        let pose = robot.fk(&q).unwrap();
        let traces = converge(&robot, &pose).unwrap();
        let reached: Vec<&BranchTrace> = traces.iter().filter(|t| !t.cpe.is_empty()).collect();
        assert!(reached.len() >= 2, "{name}: {traces:?}");
        for t in reached {
            assert_eq!(t.outcome, BranchOutcome::Converged, "{name} {t:?}");
            assert!(
                t.cpe[1] < 1e-3,
                "{name} branch {} {:?}: two iterations give {:e}",
                t.branch,
                t.class,
                t.cpe[1]
            );
            for r in ratios(t) {
                assert!(
                    r <= 0.1,
                    "{name} branch {}: ratio {r} in {:?}",
                    t.branch,
                    t.cpe
                );
            }
        }
    }
}

/// Newton tail vs the pure fixed-point iteration, same poses: same solutions, fewer
/// iterations. Prints the distributions (and the wall time of both, debug build).
#[test]
fn newton_tail_savings() {
    let pure = IterativeOptions {
        newton_threshold: None,
        warm_start: false,
        ..IterativeOptions::default()
    };
    let newton = IterativeOptions {
        warm_start: false,
        ..IterativeOptions::default()
    };
    for (k, name) in ["cylindrical1-duj", "spherical-duj", "articulated-duj"]
        .iter()
        .enumerate()
    {
        let robot = robot(name);
        let mut rng = StdRng::seed_from_u64(70 + k as u64);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let (mut ta, mut tb) = (std::time::Duration::ZERO, std::time::Duration::ZERO);
        for _ in 0..100 {
            let q = random_q(&robot, &mut rng, 50.0);
            let pose = robot.fk(&q).unwrap();
            let t0 = std::time::Instant::now();
            let ra = iterate(&robot, &pose, &pure).unwrap();
            ta += t0.elapsed();
            let t0 = std::time::Instant::now();
            let rb = iterate(&robot, &pose, &newton).unwrap();
            tb += t0.elapsed();
            for (x, y) in ra.traces.iter().zip(&rb.traces) {
                if x.outcome == BranchOutcome::Converged && y.outcome == BranchOutcome::Converged {
                    a.push(x.iterations() as f64);
                    b.push(y.iterations() as f64);
                    for (s, t) in x.solutions.iter().zip(&y.solutions) {
                        let d = s
                            .joints
                            .iter()
                            .zip(&t.joints)
                            .map(|(u, v)| kinematics::ik::wrap_angle(u - v).abs())
                            .fold(0.0, f64::max);
                        // Same solution; the pure iteration's joints are less accurate when it
                        // contracts slowly (CPE 1e-10 m can leave ~1e-8 rad in the joints).
                        assert!(d < 1e-6, "{name}: Newton tail changed the solution ({d:e})");
                    }
                }
            }
        }
        let (ma, mb) = (quantile(&mut a, 0.5), quantile(&mut b, 0.5));
        println!(
            "{name}: iterations to 1e-10 m, pure median {ma} p90 {} max {}, with Newton tail median {mb} p90 {} max {}; time {:?} vs {:?}",
            quantile(&mut a, 0.9),
            quantile(&mut a, 1.0),
            quantile(&mut b, 0.9),
            quantile(&mut b, 1.0),
            ta,
            tb
        );
        assert!(mb <= ma, "{name}: Newton tail median {mb} > pure {ma}");
        assert!(quantile(&mut b, 1.0) <= quantile(&mut a, 1.0));
    }
}

/// Near the first joint axis the iteration stalls on some branches (paper: "may diverge";
/// ERRATA: the principal branch of Cylindrical I converges 0% below r = 1 cm). The failure is
/// detected and reported, and the driver's fallback still returns FK-exact solutions.
#[test]
fn near_axis_failures_are_detected() {
    let robot = robot("cylindrical1-duj");
    let mut rng = StdRng::seed_from_u64(9);
    let mut principal_failed = 0;
    for _ in 0..20 {
        let lim = 50f64.to_radians();
        let q = [
            rng.random_range(-0.5..0.5),
            rng.random_range(-3.0..3.0),
            rng.random_range(0.002..0.008),
            rng.random_range(-3.0..3.0),
            rng.random_range(-lim..lim),
            rng.random_range(-lim..lim),
        ];
        let pose = robot.fk(&q).unwrap();
        let traces = converge(&robot, &pose).unwrap();
        for t in &traces {
            assert!(t.cpe.iter().all(|c| c.is_finite()));
            assert!(t.iterations() <= 100);
            if t.class == OffsetClass::Principal && t.outcome != BranchOutcome::Converged {
                principal_failed += 1;
                assert!(t.solutions.is_empty());
            }
        }
        let sols = solve_all(&robot, &pose).unwrap();
        for s in &sols {
            let fk = robot.fk(&s.joints).unwrap();
            assert!((translation(&fk) - translation(&pose)).norm() < 1e-9);
            assert!(rotation_angle_between(&rotation(&fk), &rotation(&pose)) < 1e-9);
        }
    }
    println!(
        "cylindrical1-duj, r in [2, 8] mm: principal branch failed in {principal_failed}/20 poses"
    );
    assert!(principal_failed >= 15, "{principal_failed}");
}
