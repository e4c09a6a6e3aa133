//! The articulated θ1-polynomial complete solver (`ik::articulated_poly`, used by
//! `CompleteSolver::solve`) against today's interval-subdivision solver
//! (`CompleteSolver::solve_subdivision`, the oracle): the same solution set on every pose,
//! the generating configuration always among them, FK closing independently.
//!
//! Pose families on the paper's articulated robot: uniform joints; θ5 or θ6 at exactly ±90°
//! (the `c5 c6 = 0` family, where the polynomial path must give up to the subdivision);
//! forearm origin within 5 cm of axis 1; θ3 near 0 (near-double roots); exact "round"
//! angles. The default test keeps to a few seconds in debug; the `#[ignore]`d one runs
//! 2,000 poses per family (`cargo test --release -p kinematics --test ik_articulated_poly --
//! --ignored --nocapture`).

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use common::robot;
use kinematics::Kinematics;
use kinematics::ik::Solution;
use kinematics::ik::articulated_poly;
use kinematics::ik::complete::{CompleteSolver, Reduction};
use kinematics::ik::numeric::{self, SplitMix64};

#[derive(Clone, Copy, Debug)]
enum Family {
    Uniform,
    WristNinety,
    NearAxis,
    ElbowStraight,
    RoundAngles,
}

fn sample(rng: &mut SplitMix64, family: Family) -> Vec<f64> {
    let mut q: Vec<f64> = (0..6).map(|_| rng.uniform(-PI, PI)).collect();
    match family {
        Family::Uniform => {}
        Family::WristNinety => {
            let j = if rng.next_f64() < 0.5 { 4 } else { 5 };
            q[j] = if rng.next_f64() < 0.5 {
                FRAC_PI_2
            } else {
                -FRAC_PI_2
            };
        }
        Family::NearAxis => loop {
            // L1 + L2 c2 + L3 c23 = ρ, |ρ| ≤ 0.05 (Table A.6 lengths 0.2, 1.0, 0.8).
            let t2 = rng.uniform(-PI, PI);
            let rho = rng.uniform(-0.05, 0.05);
            let c23 = (rho - 0.2 - t2.cos()) / 0.8;
            if c23.abs() <= 1.0 {
                let t23 = c23.acos() * if rng.next_f64() < 0.5 { 1.0 } else { -1.0 };
                q[1] = t2;
                q[2] = t23 - t2;
                break;
            }
        },
        Family::ElbowStraight => q[2] = rng.uniform(-1e-3, 1e-3),
        Family::RoundAngles => {
            for v in q.iter_mut() {
                if rng.next_f64() < 0.4 {
                    *v = [0.0, FRAC_PI_2, -FRAC_PI_2, PI - 1e-12][(rng.next_f64() * 4.0) as usize];
                }
            }
        }
    }
    q
}

fn contains(robot: &dyn Kinematics, set: &[Solution], q: &[f64], tol: f64) -> bool {
    set.iter()
        .any(|s| numeric::joint_distance(robot, &s.joints, q) < tol)
}

#[derive(Default, Debug)]
struct Tally {
    poses: usize,
    polynomial: usize,
    /// Polynomial poses with θ1 windows searched in 2-D.
    windowed: usize,
    gave_up: usize,
    solutions: usize,
    oracle_uncertified: usize,
    double_root_generators: usize,
    /// Poses with the hand's y axis vertical, solved by that reduction.
    vertical: usize,
}

fn run(family: Family, n: usize, seed: u64) -> Tally {
    let r = robot("articulated-duj");
    let solver = CompleteSolver::new(&r).unwrap();
    let mut rng = SplitMix64::new(seed);
    let mut t = Tally::default();
    for i in 0..n {
        let q = sample(&mut rng, family);
        let pose = r.fk(&q).unwrap();
        let new = solver.solve(&pose).unwrap();
        let old = solver.solve_subdivision(&pose).unwrap();
        t.poses += 1;
        match new.reduction {
            Reduction::ThetaPolynomial { degree } => {
                assert_eq!(degree, articulated_poly::H_DEGREE);
                assert!(new.certified && new.polynomial_gave_up.is_none());
                t.polynomial += 1;
                t.windowed += usize::from(new.polynomial_windows > 0);
            }
            Reduction::Subdivision => {
                assert!(new.polynomial_gave_up.is_some());
                if t.gave_up < 3 {
                    eprintln!("{family:?} #{i}: gave up: {:?}", new.polynomial_gave_up);
                }
                t.gave_up += 1;
            }
            Reduction::VerticalHand { degree } => {
                assert_eq!(degree, 2);
                assert!(new.polynomial_gave_up.is_none());
                t.vertical += 1;
            }
            other => panic!("unexpected reduction {other}"),
        }
        if !new.certified && matches!(new.reduction, Reduction::VerticalHand { .. }) {
            // The vertical-ŷ reduction uncertified (a tilt above rounding, a degenerate
            // vertical-forearm family): it must still hold the oracle's set.
            for s in &old.solutions {
                // At a singular configuration (the vertical-forearm family at a tangency: a
                // multiple root) the subdivision's Newton limits are loose representatives
                // (FK within 1e-9 lets a root of order k move by about 1e-9^(1/k): 1e-7 to
                // 1e-2 in the wrist at the round-angle poses), the closed form's exact.
                let singular = r.det(&s.joints).is_ok_and(|d| d.abs() < 1e-6);
                assert!(
                    contains(&r, &new.solutions, &s.joints, 1e-7)
                        || (singular && contains(&r, &new.solutions, &s.joints, 2e-2)),
                    "{family:?} #{i} q = {q:?}: the subdivision's {:?} missing (uncertified: {:?})",
                    s.joints,
                    new.completeness().reasons
                );
            }
            continue;
        }
        if !old.certified {
            // A degenerate pose the oracle cannot certify (e.g. P exactly L from axis 1):
            // the new answer must hold everything the oracle found.
            t.oracle_uncertified += 1;
            for s in &old.solutions {
                assert!(contains(&r, &new.solutions, &s.joints, 1e-7));
            }
            continue;
        }
        t.solutions += new.solutions.len();
        // Independent FK check of every new solution.
        for s in &new.solutions {
            let e = (r.fk(&s.joints).unwrap() - pose).abs().max();
            assert!(e < 1e-9, "{family:?} #{i}: FK error {e}");
        }
        assert_eq!(
            new.solutions.len(),
            old.solutions.len(),
            "{family:?} #{i} q = {q:?}: polynomial ({}) {} solutions, subdivision {} ({:?})",
            new.reduction,
            new.solutions.len(),
            old.solutions.len(),
            new.polynomial_gave_up
        );
        for s in &old.solutions {
            assert!(
                contains(&r, &new.solutions, &s.joints, 1e-7),
                "{family:?} #{i} q = {q:?}: subdivision solution {:?} missing",
                s.joints
            );
        }
        if new.singular_continua.is_empty() && !contains(&r, &new.solutions, &q, 1e-6) {
            // Only at the elbow singularity θ3 = 0 or π exactly, a double root of the reduced
            // system that the pose's rounding may turn into a complex pair: then the oracle
            // has no solution there either.
            assert!(
                q[2].sin().abs() < 1e-9 && !contains(&r, &old.solutions, &q, 1e-6),
                "{family:?} #{i}: generating configuration {q:?} missing"
            );
            t.double_root_generators += 1;
        }
        assert_eq!(new.singular_continua.len(), old.singular_continua.len());
    }
    t
}

#[test]
fn polynomial_matches_subdivision_on_every_family() {
    for (family, n, seed) in [
        (Family::Uniform, 60, 1),
        (Family::WristNinety, 20, 2),
        (Family::NearAxis, 20, 3),
        (Family::ElbowStraight, 20, 4),
        (Family::RoundAngles, 20, 5),
    ] {
        let t = run(family, n, seed);
        eprintln!("{family:?}: {t:?}");
        if matches!(family, Family::Uniform) {
            // Uniform poses essentially never need the fallback.
            assert!(t.polynomial * 10 >= 9 * t.poses, "{t:?}");
        }
    }
}

/// Poses that once cost the subdivision milliseconds, now certified by the polynomial path
/// with the same solution set as the subdivision: two of the benchmark's random poses
/// (four θ1 roots within 3e-5 rad, separated in 1-D by the third-order local series);
/// three nearly straight elbows (two solutions about to merge) whose θ1 windows are
/// searched in 2-D (should the 1-D isolation one day separate them, the window count
/// assertion is the one to revisit, not the solution sets); two random poses whose
/// isolation passes next to a zero of `C` (the expansion there); and two random poses with
/// a root where the closed-form recovery is ill-conditioned (`Dt ≈ 0`: ψ found in 2-D).
#[test]
fn clustered_and_merging_roots_are_certified_by_the_polynomial_path() {
    let r = robot("articulated-duj");
    let solver = CompleteSolver::new(&r).unwrap();
    let cases: [([f64; 6], bool); 9] = [
        (
            [
                -1.794514003328478,
                3.0228823641604663,
                -0.23954381666189573,
                -1.615360352056436,
                1.668939920673533,
                -1.4454378331348599,
            ],
            false,
        ),
        (
            [
                2.1945682154657575,
                1.2674260479179607,
                -0.2979903062871361,
                -0.411327955194555,
                1.6155871137677362,
                -1.1318644431154379,
            ],
            false,
        ),
        (
            [
                -1.097186191872742,
                2.918569976429062,
                0.0007808995380510528,
                -2.5731273136821873,
                1.2256537223449175,
                1.6133669064125336,
            ],
            true,
        ),
        (
            [
                2.926836736597945,
                -1.1441961182070859,
                2.541545414583247e-5,
                2.6301794032826216,
                -0.7620263238397422,
                2.7702773070823463,
            ],
            true,
        ),
        (
            [
                0.7281202685499037,
                -2.5217017487322537,
                0.0,
                FRAC_PI_2,
                1.5561080318542695,
                -2.477189273599496,
            ],
            true,
        ),
        (
            [
                2.5135823339355,
                -0.7259843992567396,
                0.5970995621435122,
                2.5585531195271507,
                -0.09686965575526685,
                1.5828586182215334,
            ],
            false,
        ),
        (
            [
                -1.6125672324907065,
                -0.6871682777455947,
                -0.05947105894376836,
                0.45249454088261887,
                -1.5536052306689299,
                1.5895578239271435,
            ],
            false,
        ),
        (
            [
                0.683974708605422,
                -2.853422071842248,
                3.0733577284818567,
                -0.5317454015135312,
                0.3306636475981697,
                2.6366592799870485,
            ],
            false,
        ),
        (
            [
                -2.141699312990101,
                -1.0180313990008418,
                -1.9884489128604375,
                2.184869086443877,
                0.9608362386837275,
                -2.1240514017316814,
            ],
            false,
        ),
    ];
    for (q, windowed) in cases {
        let pose = r.fk(&q).unwrap();
        let new = solver.solve(&pose).unwrap();
        let old = solver.solve_subdivision(&pose).unwrap();
        assert!(
            matches!(new.reduction, Reduction::ThetaPolynomial { .. }) && new.certified,
            "q = {q:?}: {:?}",
            new.polynomial_gave_up
        );
        assert_eq!(new.polynomial_windows > 0, windowed, "q = {q:?}");
        assert!(old.certified, "q = {q:?}");
        assert_eq!(new.solutions.len(), old.solutions.len(), "q = {q:?}");
        for s in &old.solutions {
            assert!(contains(&r, &new.solutions, &s.joints, 1e-7), "q = {q:?}");
        }
        assert!(contains(&r, &new.solutions, &q, 1e-6), "q = {q:?}");
    }
}

#[test]
#[ignore = "2,000 poses per family: run in release"]
fn polynomial_matches_subdivision_many_poses() {
    for (family, seed) in [
        (Family::Uniform, 11),
        (Family::WristNinety, 12),
        (Family::NearAxis, 13),
        (Family::ElbowStraight, 14),
        (Family::RoundAngles, 15),
    ] {
        let t = run(family, 2000, seed);
        eprintln!("{family:?}: {t:?}");
    }
}
