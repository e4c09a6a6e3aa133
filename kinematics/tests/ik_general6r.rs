//! The general 6R solver (`kinematics::ik::general6r`) against references computed here,
//! independently of its elimination: forward kinematics written with rotation matrices, a
//! dense many-start Levenberg–Marquardt search, the generating joint vectors, the generated
//! FANUC CRX-10iA type, and the closed-form solvers of the special robots.

// Index loops over 3×3 / 6×6 matrices read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use kinematics::Kinematics;
use kinematics::ik::general6r::{General6r, General6rAnswer};
use kinematics::ik::geometric::KinematicForm;
use kinematics::nalgebra::{Matrix4, Matrix6, Vector6};
use kinematics::schema::classify::classify;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

type M3 = [[f64; 3]; 3];
type V3 = [f64; 3];

// ---------------------------------------------------------------- independent kinematics

fn rot(k: V3, t: f64) -> M3 {
    // R = I + sin t [k]x + (1 − cos t) [k]x², with the skew matrix multiplied out.
    let kx = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
    let mut k2 = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            k2[i][j] = (0..3).map(|l| kx[i][l] * kx[l][j]).sum();
        }
    }
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] =
                if i == j { 1.0 } else { 0.0 } + t.sin() * kx[i][j] + (1.0 - t.cos()) * k2[i][j];
        }
    }
    r
}

fn mul(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|l| a[i][l] * b[l][j]).sum();
        }
    }
    r
}

fn apply(a: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| (0..3).map(|l| a[i][l] * v[l]).sum())
}

/// `R_0T, p_0T` of a kinematic form at `u`, and the world axes and axis points (for the
/// Jacobian of the search).
fn fk(form: &KinematicForm, u: &[f64; 6]) -> (M3, V3, [V3; 6], [V3; 6]) {
    let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut p = form.p[0];
    let mut axes = [[0.0; 3]; 6];
    let mut points = [[0.0; 3]; 6];
    for i in 0..6 {
        axes[i] = apply(&r, &form.h[i]);
        points[i] = p;
        r = mul(&r, &rot(form.h[i], u[i]));
        let d = apply(&r, &form.p[i + 1]);
        p = [p[0] + d[0], p[1] + d[1], p[2] + d[2]];
    }
    (mul(&r, &form.r_6t), p, axes, points)
}

fn pose_error(form: &KinematicForm, u: &[f64; 6], r: &M3, p: &V3) -> f64 {
    let (rf, pf, _, _) = fk(form, u);
    let mut e = 0.0f64;
    for i in 0..3 {
        e = e.max((pf[i] - p[i]).abs());
        for j in 0..3 {
            e = e.max((rf[i][j] - r[i][j]).abs());
        }
    }
    e
}

fn wrap(a: f64) -> f64 {
    let x = a.rem_euclid(2.0 * PI);
    if x > PI { x - 2.0 * PI } else { x }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| wrap(x - y).abs())
        .fold(0.0, f64::max)
}

fn contains(set: &[[f64; 6]], u: &[f64; 6], tol: f64) -> bool {
    set.iter().any(|s| distance(s, u) < tol)
}

// ---------------------------------------------------------------- many-start LM

/// Every solution a `starts`-start Levenberg–Marquardt search finds (uniform random starts),
/// polished to `1e-12` and deduplicated modulo 2π.
fn lm_all(form: &KinematicForm, r: &M3, p: &V3, starts: usize, seed: u64) -> Vec<[f64; 6]> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut found: Vec<[f64; 6]> = Vec::new();
    for _ in 0..starts {
        let mut u: [f64; 6] = std::array::from_fn(|_| rng.random_range(-PI..PI));
        let mut lambda = 1e-3;
        let (mut e, mut j) = residual(form, &u, r, p);
        let mut cost = e.norm_squared();
        for _ in 0..60 {
            if cost < 1e-26 {
                break;
            }
            let jt = j.transpose();
            let mut a = jt * j;
            for d in 0..6 {
                a[(d, d)] += lambda * (1.0 + a[(d, d)]);
            }
            let Some(step) = a.lu().solve(&(jt * e)) else {
                break;
            };
            let trial: [f64; 6] = std::array::from_fn(|i| u[i] + step[i]);
            let (e2, j2) = residual(form, &trial, r, p);
            let c2 = e2.norm_squared();
            if c2 < cost {
                u = trial;
                e = e2;
                j = j2;
                cost = c2;
                lambda = (lambda * 0.3).max(1e-12);
            } else {
                lambda *= 10.0;
                if lambda > 1e8 {
                    break;
                }
            }
        }
        if pose_error(form, &u, r, p) < 1e-10 {
            let u = u.map(wrap);
            if !contains(&found, &u, 1e-6) {
                found.push(u);
            }
        }
    }
    found
}

/// Residual `[p − p(u); ½ Σ r_k(u) × r_k]` and its Jacobian (geometric Jacobian).
fn residual(form: &KinematicForm, u: &[f64; 6], r: &M3, p: &V3) -> (Vector6<f64>, Matrix6<f64>) {
    let (rf, pf, axes, points) = fk(form, u);
    let mut e = Vector6::zeros();
    for i in 0..3 {
        e[i] = p[i] - pf[i];
    }
    for k in 0..3 {
        let a = [rf[0][k], rf[1][k], rf[2][k]];
        let b = [r[0][k], r[1][k], r[2][k]];
        e[3] += 0.5 * (a[1] * b[2] - a[2] * b[1]);
        e[4] += 0.5 * (a[2] * b[0] - a[0] * b[2]);
        e[5] += 0.5 * (a[0] * b[1] - a[1] * b[0]);
    }
    let mut j = Matrix6::zeros();
    for i in 0..6 {
        let w = axes[i];
        let d = [
            pf[0] - points[i][0],
            pf[1] - points[i][1],
            pf[2] - points[i][2],
        ];
        let lin = [
            w[1] * d[2] - w[2] * d[1],
            w[2] * d[0] - w[0] * d[2],
            w[0] * d[1] - w[1] * d[0],
        ];
        for k in 0..3 {
            j[(k, i)] = lin[k];
            j[(k + 3, i)] = w[k];
        }
    }
    (e, j)
}

// ---------------------------------------------------------------- random forms

fn unit(rng: &mut StdRng) -> V3 {
    loop {
        let v: V3 = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if n > 0.1 && n <= 1.0 {
            return v.map(|x| x / n);
        }
    }
}

fn random_form(rng: &mut StdRng) -> KinematicForm {
    let h = std::array::from_fn(|_| unit(rng));
    let p = std::array::from_fn(|_| std::array::from_fn(|_| rng.random_range(-0.5..0.5)));
    let r_6t = rot(unit(rng), rng.random_range(-PI..PI));
    KinematicForm { h, p, r_6t }
}

fn check_verified(form: &KinematicForm, ans: &General6rAnswer, r: &M3, p: &V3) {
    for s in &ans.solutions {
        let e = pose_error(form, s, r, p);
        assert!(e < 1e-10, "returned solution misses the pose by {e:e}");
    }
}

// ---------------------------------------------------------------- tests

#[test]
fn generating_vectors_of_random_forms_are_returned() {
    let mut rng = StdRng::seed_from_u64(6);
    let (mut poses, mut certified) = (0, 0);
    for _ in 0..20 {
        let form = random_form(&mut rng);
        let solver = General6r::new(&form).unwrap();
        for _ in 0..20 {
            let u: [f64; 6] = std::array::from_fn(|_| rng.random_range(-PI..PI));
            let (r, p, _, _) = fk(&form, &u);
            let ans = solver.solve(&r, &p);
            check_verified(&form, &ans, &r, &p);
            poses += 1;
            if ans.certified {
                certified += 1;
                assert!(
                    contains(&ans.solutions, &u, 1e-7),
                    "generating vector lost: {ans:?}"
                );
            } else {
                eprintln!("not certified: {:?}", ans.reasons);
            }
        }
    }
    eprintln!("{certified}/{poses} certified");
    assert!(certified * 10 >= poses * 9, "{certified}/{poses} certified");
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "400 poses × 2,000 LM starts take minutes unoptimised: run with --release"
)]
fn random_forms_lose_nothing_a_dense_search_finds() {
    dense_search_comparison(20, 20, 60);
}

/// Result written down (2026-12-15, release, 2 cores, 252 s): 10000/10000 poses certified;
/// 43274 solutions returned, the LM search found 43274, at most 12 in one pose. Re-run after
/// the hand-written eigen kernels and the deflation of `t = ±i` (2026-12-15, 452 s on the
/// shared machine): the same counts.
#[test]
#[ignore = "long: 200 forms × 50 poses × 2,000 LM starts; run with --release --ignored"]
fn random_forms_lose_nothing_long() {
    dense_search_comparison(200, 50, 600);
}

/// `forms` seeded generic forms × `per_form` poses; a 2,000-start LM per pose. Each pose's
/// work is independent: spread over the cores.
fn dense_search_comparison(forms: usize, per_form: usize, seed: u64) {
    use rayon::prelude::*;
    let mut rng = StdRng::seed_from_u64(seed);
    let mut jobs = Vec::new();
    for f in 0..forms {
        let form = random_form(&mut rng);
        for k in 0..per_form {
            let u: [f64; 6] = std::array::from_fn(|_| rng.random_range(-PI..PI));
            jobs.push((form, u, 1000 * f + k));
        }
    }
    let results: Vec<(usize, usize, bool)> = jobs
        .par_iter()
        .map(|(form, u, seed)| {
            let solver = General6r::new(form).unwrap();
            let (r, p, _, _) = fk(form, u);
            let ans = solver.solve(&r, &p);
            check_verified(form, &ans, &r, &p);
            let lm = lm_all(form, &r, &p, 2000, *seed as u64);
            if ans.certified {
                for s in &lm {
                    assert!(
                        contains(&ans.solutions, s, 1e-6),
                        "LM found {s:?} not returned: {ans:?}"
                    );
                }
                assert!(contains(&ans.solutions, u, 1e-7));
            }
            (ans.solutions.len(), lm.len(), ans.certified)
        })
        .collect();
    let certified = results.iter().filter(|r| r.2).count();
    let total: usize = results.iter().map(|r| r.0).sum();
    let lm_total: usize = results.iter().map(|r| r.1).sum();
    let max = results.iter().map(|r| r.0).max().unwrap();
    eprintln!(
        "{certified}/{} certified; {total} solutions returned, LM found {lm_total}; most in one pose {max}",
        results.len()
    );
    assert!(certified * 10 >= results.len() * 9);
    assert!(total >= lm_total);
}

/// A built-in robot's kinematic form and coupling inverse (`q = C⁻¹ u`).
fn form_of(robot: &dyn Kinematics) -> (KinematicForm, Vec<Vec<f64>>) {
    let chain = classify(robot.model()).chain.unwrap();
    (
        chain.kinematic_form().unwrap(),
        chain.coupling_inverse.clone(),
    )
}

fn joints(cinv: &[Vec<f64>], u: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| (0..6).map(|j| cinv[i][j] * u[j]).sum())
}

fn split(t: &Matrix4<f64>) -> (M3, V3) {
    (
        std::array::from_fn(|i| std::array::from_fn(|j| t[(i, j)])),
        std::array::from_fn(|i| t[(i, 3)]),
    )
}

fn max_diff(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).abs().max()
}

#[test]
fn fanuc_crx10ia_sixteen_solution_poses_give_sixteen() {
    use rayon::prelude::*;
    let robot = robots::FanucCrx10ia;
    let (form, cinv) = form_of(&robot);
    let solver = General6r::new(&form).unwrap();
    let mut rng = StdRng::seed_from_u64(10);
    let poses = 64;
    let qs: Vec<Vec<f64>> = (0..poses)
        .map(|_| (0..6).map(|_| rng.random_range(-PI..PI)).collect())
        .collect();
    // (certified, LM found 16) per pose; the poses are independent: spread over the cores.
    let results: Vec<(bool, bool)> = qs
        .par_iter()
        .enumerate()
        .map(|(k, q)| {
            let t = robot.fk(q).unwrap();
            let (r, p) = split(&t);
            let ans = solver.solve(&r, &p);
            for u in &ans.solutions {
                let qs = joints(&cinv, u);
                let e = max_diff(&robot.fk(&qs).unwrap(), &t);
                assert!(e < 1e-10, "CRX solution misses by {e:e}");
            }
            let q6: [f64; 6] = q.clone().try_into().unwrap();
            let back: Vec<[f64; 6]> = ans.solutions.iter().map(|u| joints(&cinv, u)).collect();
            let lm = lm_all(&form, &r, &p, 2000, 77 + k as u64);
            if ans.certified {
                assert!(contains(&back, &q6, 1e-7), "generating q lost");
                for s in &lm {
                    assert!(
                        contains(&ans.solutions, s, 1e-6),
                        "LM found {s:?}, not returned"
                    );
                }
            } else {
                eprintln!("CRX pose {k} not certified: {:?}", ans.reasons);
            }
            if lm.len() == 16 {
                assert_eq!(ans.solutions.len(), 16, "a 16-solution pose (by LM)");
            }
            eprintln!(
                "CRX pose {k}: {} solutions, LM {}",
                ans.solutions.len(),
                lm.len()
            );
            (ans.certified, lm.len() == 16)
        })
        .collect();
    let certified = results.iter().filter(|r| r.0).count();
    let sixteen = results.iter().filter(|r| r.1).count();
    eprintln!("CRX: {certified}/{poses} certified, {sixteen} poses with 16 solutions");
    assert!(sixteen >= 1, "no 16-solution pose among the samples");
    assert!(certified * 10 >= poses * 9);
}

/// Manocha & Canny (1994), "Efficient inverse kinematics for general 6R manipulators", IEEE
/// Trans. Robotics and Automation 10(5), Table I (problem 6 of Wampler & Morgan 1991, a
/// variant of Manseur & Doty's 16-solution arm), standard DH: `a = (0.3, 1, 0, 1.5, 0, 0)`,
/// `d = (0, 0, 0.2, 0, 0, 0)`, `alpha = (90°, 1°, 90°, 1°, 90°, 1°)`. The scanned table's `alpha3`
/// is illegible; 90° is the only value for which the paper's 16 solutions (Table III, given
/// to 0.01°) share one pose (their poses agree to 4.4e-4; for 0°, 1° or −90° they differ by
/// more than 1.9). The target is the pose of Table III's first solution; every one of the
/// paper's 16 joint vectors must be among ours (within 0.1°, the table's rounding moving the
/// pose by about 4e-4) and there must be exactly 16.
#[test]
fn manocha_canny_table_i_gives_all_sixteen() {
    const TOML: &str = r#"
[robot]
name = "manocha-canny-1994"
description = "Manocha & Canny 1994, Table I (16 real IK solutions)"
convention = "standard"
angle_unit = "degrees"

[[joints]]
name = "t1"
kind = "revolute"
[[joints]]
name = "t2"
kind = "revolute"
[[joints]]
name = "t3"
kind = "revolute"
[[joints]]
name = "t4"
kind = "revolute"
[[joints]]
name = "t5"
kind = "revolute"
[[joints]]
name = "t6"
kind = "revolute"

[[rows]]
label = "1"
alpha = 90
a = 0.3
theta = "t1"
d = 0
[[rows]]
label = "2"
alpha = 1
a = 1.0
theta = "t2"
d = 0
[[rows]]
label = "3"
alpha = 90
a = 0
theta = "t3"
d = 0.2
[[rows]]
label = "4"
alpha = 1
a = 1.5
theta = "t4"
d = 0
[[rows]]
label = "5"
alpha = 90
a = 0
theta = "t5"
d = 0
[[rows]]
label = "6"
alpha = 1
a = 0
theta = "t6"
d = 0
"#;
    // Table III of the paper, degrees.
    const TABLE_III: [[f64; 6]; 16] = [
        [-96.28, -6.27, 179.96, 38.48, 52.55, -39.40],
        [-120.78, 172.33, -179.07, 31.33, -146.71, 142.82],
        [88.67, -176.72, -176.72, -63.24, 157.19, 140.43],
        [113.84, 5.30, -177.74, -55.92, -62.98, -43.37],
        [-178.12, 108.19, -147.73, -5.69, -164.67, 179.58],
        [168.32, -103.89, 146.60, -17.24, -171.87, 98.16],
        [-12.94, -105.09, -114.97, 3.02, 7.41, -79.42],
        [2.51, 108.07, 112.04, -10.52, 0.00, -0.10],
        [2.51, 108.07, -67.95, -169.47, 179.99, 179.89],
        [-12.94, -105.09, 65.02, 176.97, 172.58, 100.57],
        [168.32, -103.89, -33.39, -162.75, -8.12, -81.83],
        [-178.12, 108.19, 32.26, -174.30, -15.32, -0.41],
        [88.67, -176.72, 3.27, -116.75, 22.80, -39.56],
        [-96.28, -6.27, -0.03, 141.51, 127.44, 140.59],
        [-120.78, 172.33, 0.92, 148.66, -33.28, -37.17],
        [113.84, 5.30, 2.25, -124.07, -117.01, 136.62],
    ];
    let robot = kinematics::DhRobot::from_toml(TOML, "manocha-canny-1994.toml").unwrap();
    let solver = General6r::from_model(robot.model()).unwrap();
    let q1 = TABLE_III[0].map(f64::to_radians);
    let t = robot.fk(&q1).unwrap();
    let ans = solver.solve_pose(&t);
    let ours: Vec<[f64; 6]> = ans
        .solutions
        .iter()
        .map(|u| solver.joint_variables(u))
        .collect();
    for q in &ours {
        assert!(max_diff(&robot.fk(q).unwrap(), &t) < 1e-10);
    }
    eprintln!(
        "Manocha-Canny Table I: {} solutions, certified {}, {:?}",
        ours.len(),
        ans.certified,
        ans.reasons
    );
    assert_eq!(ours.len(), 16, "{ans:?}");
    for (k, paper) in TABLE_III.iter().enumerate() {
        let p = paper.map(f64::to_radians);
        let matches = ours
            .iter()
            .filter(|q| distance(&q[..], &p) < 0.1f64.to_radians())
            .count();
        assert_eq!(
            matches,
            1,
            "Table III solution {}: {matches} matches",
            k + 1
        );
    }
}

#[test]
fn closed_form_robots_get_the_same_sets() {
    use kinematics::ik::limits::Representatives;
    use kinematics::ik::solver::{SolveOptions, solve_all_with};
    let opts = SolveOptions {
        representatives: Representatives::OnePerTurn,
        ..SolveOptions::default()
    };
    let robots: [(&str, &dyn Kinematics); 5] = [
        ("puma560", &robots::Puma560),
        ("ur5e", &robots::Ur5e),
        ("ur10e", &robots::Ur10e),
        ("kuka-kr6-r900", &robots::KukaKr6R900),
        ("abb-irb2400", &robots::AbbIrb2400),
    ];
    for (name, robot) in robots {
        let (form, cinv) = form_of(robot);
        let solver = General6r::new(&form).unwrap();
        let mut rng = StdRng::seed_from_u64(5);
        let mut certified = 0;
        for _ in 0..20 {
            let q: Vec<f64> = (0..6).map(|_| rng.random_range(-PI..PI)).collect();
            let t = robot.fk(&q).unwrap();
            let (r, p) = split(&t);
            let ans = solver.solve(&r, &p);
            let closed: Vec<[f64; 6]> = solve_all_with(robot, &t, &opts)
                .unwrap()
                .into_iter()
                .map(|s| s.joints.try_into().unwrap())
                .collect();
            let ours: Vec<[f64; 6]> = ans.solutions.iter().map(|u| joints(&cinv, u)).collect();
            for s in &ours {
                assert!(max_diff(&robot.fk(s).unwrap(), &t) < 1e-10);
            }
            if ans.certified {
                certified += 1;
                for s in &closed {
                    assert!(
                        contains(&ours, s, 1e-6),
                        "{name}: closed form {s:?} not returned: {} of {}, {ans:?}",
                        ours.len(),
                        closed.len()
                    );
                }
                assert_eq!(ours.len(), closed.len(), "{name}");
            } else {
                eprintln!(
                    "{name}: not certified ({} of {}): {:?}",
                    ours.len(),
                    closed.len(),
                    ans.reasons
                );
            }
        }
        eprintln!("{name}: {certified}/20 certified");
        // Special geometry goes through the perturbed variants (module docs); measured
        // certification on these robots is 19/20 or better.
        assert!(certified >= 18, "{name}: {certified}/20 certified");
    }
}

/// Turns every axis by about `angle` and moves every inner offset by about `length`
/// (seeded): a near-special copy of a special robot.
fn nudge(form: &KinematicForm, angle: f64, length: f64, rng: &mut StdRng) -> KinematicForm {
    let mut out = *form;
    for h in &mut out.h {
        *h = apply(&rot(unit(rng), angle), h);
    }
    for p in &mut out.p[1..6] {
        let d = unit(rng);
        *p = std::array::from_fn(|i| p[i] + length * d[i]);
    }
    out
}

#[test]
fn near_special_robots_lose_nothing() {
    // PUMA, UR5e and FANUC CRX-10iA forms with every axis 1e-4 rad off and every offset
    // 1e-5 m off: the intersections, parallelisms and 90° twists are broken by tiny amounts.
    // Nothing a 2,000-start LM search finds may be missing, certified or not.
    let mut rng = StdRng::seed_from_u64(99);
    let (mut poses, mut certified) = (0, 0);
    let robots: [&dyn Kinematics; 3] = [&robots::Puma560, &robots::Ur5e, &robots::FanucCrx10ia];
    for robot in robots {
        let (exact, _) = form_of(robot);
        let form = nudge(&exact, 1e-4, 1e-5, &mut rng);
        let solver = General6r::new(&form).unwrap();
        for k in 0..8 {
            let u: [f64; 6] = std::array::from_fn(|_| rng.random_range(-PI..PI));
            let (r, p, _, _) = fk(&form, &u);
            let ans = solver.solve(&r, &p);
            check_verified(&form, &ans, &r, &p);
            poses += 1;
            assert!(
                contains(&ans.solutions, &u, 1e-7),
                "{}: {ans:?}",
                robot.name()
            );
            for s in lm_all(&form, &r, &p, 2000, 500 + k) {
                assert!(
                    contains(&ans.solutions, &s, 1e-6),
                    "{}: LM found {s:?}: {ans:?}",
                    robot.name()
                );
            }
            if ans.certified {
                certified += 1;
            } else {
                eprintln!("{}: not certified: {:?}", robot.name(), ans.reasons);
            }
        }
    }
    eprintln!("near-special: {certified}/{poses} certified");
}

#[test]
fn bad_input_gets_typed_errors_not_panics() {
    use kinematics::ik::general6r::{General6rError, Uncertainty};
    let mut rng = StdRng::seed_from_u64(1);
    let mut form = random_form(&mut rng);
    let good = General6r::new(&form).unwrap();
    let nan = [[f64::NAN; 3]; 3];
    let ans = good.solve(&nan, &[0.0; 3]);
    assert!(!ans.certified && ans.solutions.is_empty());
    assert_eq!(ans.reasons, vec![Uncertainty::NonFiniteTarget]);
    // An unreachable position: nothing returned (the claim is still checked, not assumed).
    let far = good.solve(&form.r_6t, &[100.0, 0.0, 0.0]);
    assert!(far.solutions.is_empty());
    form.h[2] = [2.0, 0.0, 0.0];
    assert!(matches!(
        General6r::new(&form),
        Err(General6rError::NotUnitAxis { index: 2, .. })
    ));
    form.h[2] = [1.0, 0.0, 0.0];
    form.p[3][1] = f64::INFINITY;
    assert_eq!(
        General6r::new(&form).unwrap_err(),
        General6rError::NonFinite
    );
}

#[test]
#[ignore = "timing print: run with --release --ignored --nocapture"]
fn median_time_per_pose() {
    use std::time::Instant;
    let mut rng = StdRng::seed_from_u64(3);
    let report = |name: &str, form: &KinematicForm, rng: &mut StdRng| {
        let solver = General6r::new(form).unwrap();
        let mut times = Vec::new();
        for _ in 0..200 {
            let u: [f64; 6] = std::array::from_fn(|_| rng.random_range(-PI..PI));
            let (r, p, _, _) = fk(form, &u);
            let t = Instant::now();
            let ans = solver.solve(&r, &p);
            times.push(t.elapsed().as_secs_f64() * 1e6);
            std::hint::black_box(ans);
        }
        times.sort_by(f64::total_cmp);
        eprintln!(
            "{name}: median {:.0} µs, p99 {:.0} µs per pose",
            times[100], times[197]
        );
    };
    let generic = random_form(&mut rng);
    report("random generic 6R", &generic, &mut rng);
    let (crx, _) = form_of(&robots::FanucCrx10ia);
    report("FANUC CRX-10iA", &crx, &mut rng);
}

#[test]
fn singular_poses_with_a_continuum_are_not_certified() {
    // PUMA 560 with θ5 = 0 (axes 4 and 6 aligned: θ4 + θ6 is a continuum) and UR5e with
    // θ5 = 0 (axes 2, 3, 4 and 6 parallel: a continuum as well): no claim of completeness, no panic, every
    // returned vector verified.
    let cases: [(&dyn Kinematics, [f64; 6]); 2] = [
        (&robots::Puma560, [0.3, -0.7, 0.4, 0.9, 0.0, -0.5]),
        (&robots::Ur5e, [0.3, -1.1, 1.3, -0.6, 0.0, 0.3]),
    ];
    for (robot, q) in cases {
        let (form, cinv) = form_of(robot);
        let solver = General6r::new(&form).unwrap();
        let t = robot.fk(&q).unwrap();
        let (r, p) = split(&t);
        let ans = solver.solve(&r, &p);
        for u in &ans.solutions {
            assert!(max_diff(&robot.fk(&joints(&cinv, u)).unwrap(), &t) < 1e-10);
        }
        eprintln!(
            "{}: {} isolated points, certified {}, {:?}",
            robot.name(),
            ans.solutions.len(),
            ans.certified,
            ans.reasons
        );
        assert!(
            !ans.certified,
            "{}: a continuum called complete",
            robot.name()
        );
        // The statement for reports says why, one sentence per distinct reason.
        let c = ans.completeness();
        assert!(!c.certified);
        assert!(!c.reasons.is_empty(), "{}: no reason given", robot.name());
        assert!(c.reasons.iter().all(|r| !r.is_empty()));
    }
}

#[test]
fn completeness_reaches_the_driver_answer() {
    use kinematics::ik::solver::{SolveOptions, solve_all_with_completeness};
    // The CRX (no closed form): the driver uses the general 6R elimination and says whether
    // its answer is complete; the generating joint vector is among the solutions.
    let crx = robots::FanucCrx10ia;
    let q = [0.4, -0.3, 0.9, 1.2, -0.8, 2.1];
    let t = crx.fk(&q).unwrap();
    let (solutions, complete) =
        solve_all_with_completeness(&crx, &t, &SolveOptions::default()).expect("reachable pose");
    let c = complete;
    assert!(c.certified && c.reasons.is_empty(), "{c:?}");
    assert!(solutions.iter().any(|s| distance(&s.joints, &q) < 1e-7));
    for s in &solutions {
        assert_eq!(s.method.as_str(), "general-6r");
        assert!(max_diff(&crx.fk(&s.joints).unwrap(), &t) < 1e-9);
    }
    // A robot with a closed form: certified by its structure.
    let puma = robots::Puma560;
    let t = puma.fk(&q).unwrap();
    let (_, complete) =
        solve_all_with_completeness(&puma, &t, &SolveOptions::default()).expect("reachable");
    assert!(complete.certified && complete.reasons.is_empty());
}

#[test]
fn from_model_maps_answers_to_the_controllers_joints() {
    // The CRX's J3 is coupled (`theta3 = J2 + J3`): answers in joints through C⁻¹.
    let robot = robots::FanucCrx10ia;
    let solver = General6r::from_model(robot.model()).unwrap();
    let q = [0.4, -0.3, 0.9, 1.2, -0.8, 2.1];
    let t = robot.fk(&q).unwrap();
    let ans = solver.solve_pose(&t);
    assert!(ans.certified, "{:?}", ans.reasons);
    let qs: Vec<[f64; 6]> = ans
        .solutions
        .iter()
        .map(|u| solver.joint_variables(u))
        .collect();
    assert!(contains(&qs, &q, 1e-7));
    for s in &qs {
        assert!(max_diff(&robot.fk(s).unwrap(), &t) < 1e-10);
    }
    // A prismatic robot is refused with a typed error.
    let cart = kinematics::DhRobot::from_path(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../robots/toml/cartesian-duj.toml"
    )))
    .unwrap();
    assert!(General6r::from_model(cart.model()).is_err());
}

/// Home-like poses of the FANUC CRX-10iA are singular (`det J = 0` at the generating joints,
/// checked): several of their solutions are multiple roots, where Newton converges only
/// linearly. The driver's answer (one joint vector per solution modulo 2π, deduplicated at
/// 1e-6) must hold each solution once: no two of its joint vectors within 1e-3 of each other
/// modulo 2π (before the polish went on to the rounding floor, the zero pose gave 11, some
/// of them copies of one solution 2e-6 apart, for 6 solutions), every one verified, the
/// generating joints among them, and every solution a 2,000-start Levenberg–Marquardt
/// search finds within 1e-4 of a returned one (its FK tolerance of 1e-10 leaves the joints
/// of a double root about 1e-5 loose). An answer not certified must say that solutions are
/// at a singular configuration (q = 0: two of its six).
#[test]
fn fanuc_crx10ia_home_poses_give_each_solution_once() {
    use kinematics::ik::limits::Representatives;
    use kinematics::ik::solver::SolveOptions;
    let robot = robots::FanucCrx10ia;
    let (form, cinv) = form_of(&robot);
    let deg = PI / 180.0;
    let opts = SolveOptions {
        representatives: Representatives::OnePerTurn,
        ..SolveOptions::default()
    };
    for q in [
        [0.0; 6],
        [90.0 * deg, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 30.0 * deg, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 30.0 * deg, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 90.0 * deg, 0.0, 0.0],
    ] {
        assert!(robot.det(&q).unwrap().abs() < 1e-9, "{q:?} is not singular");
        let t = robot.fk(&q).unwrap();
        let (found, complete) =
            kinematics::ik::solver::solve_all_with_completeness(&robot, &t, &opts).unwrap();
        // Where the perturbed chains disagree, the answer says that solutions merge there.
        assert!(
            complete.certified
                || complete
                    .reasons
                    .iter()
                    .any(|r| r.contains("at a singular configuration")),
            "{q:?}: {:?}",
            complete.reasons
        );
        let back: Vec<[f64; 6]> = found
            .iter()
            .map(|s| s.joints.clone().try_into().unwrap())
            .collect();
        for (i, a) in back.iter().enumerate() {
            let e = max_diff(&robot.fk(a).unwrap(), &t);
            assert!(e < 1e-10, "{q:?}: solution misses by {e:e}");
            for b in &back[i + 1..] {
                assert!(
                    distance(a, b) > 1e-3,
                    "{q:?}: near-copies {a:?} and {b:?} ({:e} apart)",
                    distance(a, b)
                );
            }
        }
        assert!(contains(&back, &q, 1e-7), "{q:?}: generating joints lost");
        let (r, p) = split(&t);
        for u in lm_all(&form, &r, &p, 2000, 5) {
            let s = joints(&cinv, &u);
            assert!(
                contains(&back, &s, 1e-4),
                "{q:?}: LM found {s:?}, not returned"
            );
        }
    }
}
