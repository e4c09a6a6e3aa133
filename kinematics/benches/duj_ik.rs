//! The articulated-DUJ inverse over 1,024 seeded reachable poses (all six joints uniform in
//! `[−π, π)`, pose = FK), generated code (`robots::ArticulatedDuj`) and the run-time
//! interpreter, in one run: every solution (the driver's free function and the prepared
//! solver), the complete solver alone (prepared), the paper's iteration (the free function
//! and the prepared one), the nearest solution to the zero seed (free and prepared), and a
//! minimal bisector fixed-point iteration written here as the reference (8 runs, trig arm
//! solve, no completeness proof, no FK check), and branch following from the zero seed
//! (`PreparedSolver::on_seed_branch`: one run when the seed's branch is certified). The
//! group `duj_ik_home_poses` times every solution at four singular home-like poses, one
//! pose per function; `duj_ik_vertical_hand` every solution at 256 poses with the hand's y
//! axis exactly vertical (the vertical-ŷ reduction), after a per-pose pass like the above.
//!
//! One criterion iteration solves all 1,024 poses: divide by 1,024 for the mean per pose
//! (criterion's throughput line gives poses/s). Before the criterion groups, a per-pose
//! timing pass (each pose the minimum of 3 runs, `std::time::Instant`) prints median / p90 /
//! p99 / max per method, the fast-path certificate rate, and how many of the complete
//! solver's solutions each iteration finds.
//!
//! Reproduce: `cargo bench -p kinematics --bench duj_ik -- --warm-up-time 1 --measurement-time 3`.

use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kinematics::Kinematics;
use kinematics::ik::complete::{CompleteSolver, Reduction};
use kinematics::ik::iterative::{self, IterativeOptions};
use kinematics::ik::prepared::{PreparedIteration, PreparedSolver};
use kinematics::ik::solver;
use kinematics::ik::structure::{ArmLengths, ik_structure};
use kinematics::ik::wrist::{OffsetClass, duj_class_from_principal, duj_principal};
use nalgebra::{Matrix4, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const POSES: usize = 1024;

fn poses(robot: &dyn Kinematics, seed: u64) -> Vec<Matrix4<f64>> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..POSES)
        .map(|_| {
            let q: [f64; 6] = core::array::from_fn(|_| rng.random_range(-PI..PI));
            robot.fk_unchecked(&q)
        })
        .collect()
}

/// The minimal bisector iteration: the articulated arm in closed form with trig
/// (`θ1 = atan2`, `ψ = atan2 ± acos`, `sin_cos`), `W ← P − σ L normalize(ẑ_F + ŷ)` to CPE
/// < 1e-10 m (at most 100 iterations), then the DUJ wrist closed form on the robot's forearm
/// chain. No restarts, no stagnation test, no FK check.
struct Bisector<'a> {
    robot: &'a dyn Kinematics,
    l: f64,
    l1: f64,
    l2: f64,
    l3: f64,
    joints: [usize; 3],
    offsets: [f64; 3],
    wrist: [usize; 3],
}

impl<'a> Bisector<'a> {
    fn new(robot: &'a dyn Kinematics) -> Self {
        let s = ik_structure(robot.model()).unwrap().unwrap();
        let ArmLengths::Articulated { l1, l2, l3 } = s.arm.lengths else {
            panic!("articulated arm expected")
        };
        let kinematics::ik::structure::WristStructure::Duj { joints, offset } = s.wrist else {
            panic!("DUJ wrist expected")
        };
        Bisector {
            robot,
            l: offset,
            l1,
            l2,
            l3,
            joints: s.arm.joints,
            offsets: s.arm.offsets,
            wrist: joints,
        }
    }

    /// Every converged run's two wrist twins; returns how many joint vectors were written.
    fn solve(&self, pose: &Matrix4<f64>, out: &mut [[f64; 6]; 16]) -> usize {
        let p = Vector3::new(pose[(0, 3)], pose[(1, 3)], pose[(2, 3)]);
        let y = Vector3::new(pose[(0, 1)], pose[(1, 1)], pose[(2, 1)]);
        let mut count = 0;
        for b in 0..4 {
            for class in OffsetClass::BOTH {
                let sl = class.sign() * self.l;
                let mut w = p;
                let mut arm = None;
                for _ in 0..100 {
                    let t1 = w.y.atan2(w.x) + if b >> 1 == 0 { 0.0 } else { PI };
                    let (s1, c1) = t1.sin_cos();
                    let k3 = c1 * w.x + s1 * w.y - self.l1;
                    let d = k3.hypot(w.z);
                    let m = (k3 * k3 + w.z * w.z + self.l3 * self.l3 - self.l2 * self.l2)
                        / (2.0 * self.l3);
                    if m.abs() > d {
                        break;
                    }
                    let delta = (m / d).acos();
                    let psi = w.z.atan2(k3) + if b & 1 == 0 { delta } else { -delta };
                    let (sp, cp) = psi.sin_cos();
                    let v = Vector3::new(c1 * cp, s1 * cp, sp) + y;
                    let next = p - v * (sl / v.norm());
                    let cpe = (next - w).norm();
                    if cpe < 1e-10 {
                        let t2 = (w.z - self.l3 * sp).atan2(k3 - self.l3 * cp);
                        arm = Some([t1, t2, psi - t2]);
                        break;
                    }
                    w = next;
                }
                let Some(x) = arm else { continue };
                let mut q = [0.0; 6];
                for k in 0..3 {
                    q[self.joints[k]] = x[k] - self.offsets[k];
                }
                let t_f = self.robot.forearm_unchecked(&q).unwrap();
                let r_f = t_f.fixed_view::<3, 3>(0, 0).into_owned();
                let r = pose.fixed_view::<3, 3>(0, 0).into_owned();
                let Ok(pr) = duj_principal(&(r_f.transpose() * r)) else {
                    continue;
                };
                for angles in duj_class_from_principal(&pr, class) {
                    let mut qq = q;
                    for k in 0..3 {
                        qq[self.wrist[k]] = angles[k];
                    }
                    out[count] = qq;
                    count += 1;
                }
            }
        }
        count
    }
}

fn percentiles(mut t: Vec<f64>) -> String {
    t.sort_by(f64::total_cmp);
    let at = |f: f64| t[((t.len() - 1) as f64 * f).round() as usize] * 1e6;
    format!(
        "median {:8.2} µs  p90 {:8.2} µs  p99 {:9.2} µs  max {:9.2} µs",
        at(0.5),
        at(0.9),
        at(0.99),
        at(1.0)
    )
}

fn per_pose<F: FnMut(&Matrix4<f64>)>(targets: &[Matrix4<f64>], mut f: F) -> Vec<f64> {
    targets
        .iter()
        .map(|t| {
            (0..3)
                .map(|_| {
                    let start = Instant::now();
                    f(t);
                    start.elapsed().as_secs_f64()
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect()
}

/// How many of `reference`'s solutions have a joint vector in `found` within 1e-6 (wrapped).
fn matched(reference: &[Vec<f64>], found: &[[f64; 6]]) -> usize {
    reference
        .iter()
        .filter(|r| {
            found.iter().any(|f| {
                r.iter().zip(f).all(|(a, b)| {
                    let d = (a - b).rem_euclid(2.0 * PI);
                    d.min(2.0 * PI - d) < 1e-6
                })
            })
        })
        .count()
}

fn report(label: &str, robot: &dyn Kinematics, targets: &[Matrix4<f64>]) {
    let complete = CompleteSolver::new(robot).unwrap();
    let prepared = PreparedSolver::new(robot).unwrap();
    let iteration = PreparedIteration::new(robot).unwrap();
    let bisector = Bisector::new(robot);
    let opts = IterativeOptions::default();
    let zero = [0.0; 6];
    // Coverage: the complete solver's solutions found by each iteration.
    let (mut total, mut by_prepared, mut by_bisector, mut by_free, mut certified) = (0, 0, 0, 0, 0);
    let mut boxes = Vec::new();
    let (mut by_polynomial, mut disagree) = (0, 0);
    let mut gave_up: Vec<String> = Vec::new();
    for t in targets {
        let c = complete.solve(t).unwrap();
        let old = complete.solve_subdivision(t).unwrap();
        boxes.push(old.boxes as f64 * 1e-6);
        if matches!(c.reduction, Reduction::ThetaPolynomial { .. }) {
            by_polynomial += 1;
        } else if let Some(why) = &c.polynomial_gave_up {
            gave_up.push(why.clone());
        }
        let same = c.solutions.len() == old.solutions.len()
            && old.solutions.iter().all(|o| {
                let found: Vec<[f64; 6]> = c
                    .solutions
                    .iter()
                    .map(|s| core::array::from_fn(|k| s.joints[k]))
                    .collect();
                matched(std::slice::from_ref(&o.joints), &found) == 1
            });
        if !same {
            disagree += 1;
        }
        let reference: Vec<Vec<f64>> = c.solutions.iter().map(|s| s.joints.clone()).collect();
        total += reference.len();
        let set = iteration.iterate(t, &opts).unwrap();
        let found: Vec<[f64; 6]> = set.solutions().copied().collect();
        by_prepared += matched(&reference, &found);
        let mut buf = [[0.0; 6]; 16];
        let n = bisector.solve(t, &mut buf);
        by_bisector += matched(&reference, &buf[..n]);
        let free: Vec<[f64; 6]> = iterative::iterate(robot, t, &opts)
            .unwrap()
            .solutions()
            .iter()
            .map(|s| core::array::from_fn(|k| s.joints[k]))
            .collect();
        by_free += matched(&reference, &free);
        if complete.certificate(t).unwrap().holds {
            certified += 1;
        }
        // The prepared answers agree with the driver's.
        let a = prepared.solve_all(t).map(|v| v.len()).unwrap_or(0);
        let b = solver::solve_all(robot, t).map(|v| v.len()).unwrap_or(0);
        assert_eq!(
            a, b,
            "{label}: prepared solve_all disagrees with the driver"
        );
    }
    let seed_branch = targets
        .iter()
        .filter(|t| prepared.on_seed_branch(t, &zero).unwrap().is_some())
        .count();
    eprintln!(
        "duj_ik/{label}: the zero seed's own branch is certified (on_seed_branch answers) on {seed_branch}/{POSES} poses"
    );
    eprintln!(
        "duj_ik/{label}: θ1 polynomial certified on {by_polynomial}/{POSES} poses (gave up on {}: {:?}); solution sets differing from the subdivision: {disagree}",
        gave_up.len(),
        gave_up
    );
    let pct = |n: usize| 100.0 * n as f64 / total as f64;
    eprintln!(
        "duj_ik/{label}: {total} solutions ({:.2}/pose) by the complete solver; found by prepared iterate {:.1}%, free iterate {:.1}%, minimal bisector {:.1}%; certificate holds on {certified}/{POSES}; subdivision boxes {}",
        total as f64 / POSES as f64,
        pct(by_prepared),
        pct(by_free),
        pct(by_bisector),
        percentiles(boxes).replace(" µs", "")
    );
    let rows: [(&str, Vec<f64>); 10] = [
        (
            "solve_all (driver)",
            per_pose(targets, |t| {
                black_box(solver::solve_all(robot, t).ok());
            }),
        ),
        (
            "solve_all (prepared)",
            per_pose(targets, |t| {
                black_box(prepared.solve_all(t).ok());
            }),
        ),
        (
            "complete alone (prepared)",
            per_pose(targets, |t| {
                black_box(complete.solve(t).ok());
            }),
        ),
        (
            "complete, subdivision only (old)",
            per_pose(targets, |t| {
                black_box(complete.solve_subdivision(t).ok());
            }),
        ),
        (
            "iterate (free fn)",
            per_pose(targets, |t| {
                black_box(iterative::iterate(robot, t, &opts).ok());
            }),
        ),
        (
            "iterate (prepared)",
            per_pose(targets, |t| {
                black_box(iteration.iterate(t, &opts).ok());
            }),
        ),
        (
            "minimal bisector",
            per_pose(targets, |t| {
                let mut buf = [[0.0; 6]; 16];
                black_box(bisector.solve(t, &mut buf));
            }),
        ),
        (
            "nearest, zero seed (driver)",
            per_pose(targets, |t| {
                black_box(solver::solve_nearest(robot, t, &zero).ok());
            }),
        ),
        (
            "nearest, zero seed (prepared)",
            per_pose(targets, |t| {
                black_box(prepared.nearest(t, &zero).ok());
            }),
        ),
        (
            "zero seed's branch (prepared)",
            per_pose(targets, |t| {
                black_box(prepared.on_seed_branch(t, &zero).ok());
            }),
        ),
    ];
    for (name, times) in rows {
        eprintln!("duj_ik/{label}: {name:34} {}", percentiles(times));
    }
}

fn bench(c: &mut Criterion) {
    let interpreted = robots::BUILTIN
        .iter()
        .find(|b| b.name == "articulated-duj")
        .unwrap()
        .interpreted();
    let cases: [(&str, &dyn Kinematics); 2] = [
        ("generated", &robots::ArticulatedDuj),
        ("interpreter", &interpreted),
    ];
    let targets = poses(&robots::ArticulatedDuj, 7);
    for (label, robot) in cases {
        report(label, robot, &targets);
        let complete = CompleteSolver::new(robot).unwrap();
        let prepared = PreparedSolver::new(robot).unwrap();
        let iteration = PreparedIteration::new(robot).unwrap();
        let bisector = Bisector::new(robot);
        let opts = IterativeOptions::default();
        let zero = [0.0; 6];
        let mut group = c.benchmark_group(format!("duj_ik_1024_poses/{label}"));
        group.throughput(Throughput::Elements(POSES as u64));
        group.sample_size(10);
        group.bench_function("solve_all_driver", |b| {
            b.iter(|| {
                for t in &targets {
                    black_box(solver::solve_all(robot, t).ok());
                }
            })
        });
        group.bench_function("solve_all_prepared", |b| {
            b.iter(|| {
                for t in &targets {
                    black_box(prepared.solve_all(t).ok());
                }
            })
        });
        group.bench_function("complete_prepared", |b| {
            b.iter(|| {
                for t in &targets {
                    black_box(complete.solve(t).ok());
                }
            })
        });
        group.bench_function("complete_subdivision_old", |b| {
            b.iter(|| {
                for t in &targets {
                    black_box(complete.solve_subdivision(t).ok());
                }
            })
        });
        group.bench_function("iterate_free", |b| {
            b.iter(|| {
                for t in &targets {
                    black_box(iterative::iterate(robot, t, &opts).ok());
                }
            })
        });
        group.bench_function("iterate_prepared", |b| {
            b.iter(|| {
                for t in &targets {
                    black_box(iteration.iterate(t, &opts).ok());
                }
            })
        });
        group.bench_function("minimal_bisector", |b| {
            b.iter(|| {
                let mut buf = [[0.0; 6]; 16];
                for t in &targets {
                    black_box(bisector.solve(t, &mut buf));
                }
            })
        });
        group.bench_function("nearest_zero_seed_driver", |b| {
            b.iter(|| {
                for t in &targets {
                    black_box(solver::solve_nearest(robot, t, &zero).ok());
                }
            })
        });
        group.bench_function("nearest_zero_seed_prepared", |b| {
            b.iter(|| {
                for t in &targets {
                    black_box(prepared.nearest(t, &zero).ok());
                }
            })
        });
        group.bench_function("zero_seed_branch_prepared", |b| {
            b.iter(|| {
                for t in &targets {
                    black_box(prepared.on_seed_branch(t, &zero).ok());
                }
            })
        });
        group.finish();
    }
    home_poses(c);
    vertical_hand_poses(c);
}

/// Every solution at 256 seeded poses with the hand's y axis exactly vertical (`ŷ = ±z`,
/// x at a random azimuth, the position of a random configuration's): the vertical-ŷ
/// reduction of the complete solver (`kinematics::ik::articulated_vertical`).
fn vertical_hand_poses(c: &mut Criterion) {
    let robot = &robots::ArticulatedDuj;
    let prepared = PreparedSolver::new(robot).unwrap();
    let mut rng = StdRng::seed_from_u64(23);
    let targets: Vec<Matrix4<f64>> = (0..256)
        .map(|k| {
            let q: [f64; 6] = core::array::from_fn(|_| rng.random_range(-PI..PI));
            let mut t = robot.fk_unchecked(&q);
            let (sa, ca) = rng.random_range(-PI..PI).sin_cos();
            let up = if k % 2 == 0 { 1.0 } else { -1.0 };
            let columns = [[ca, sa, 0.0], [0.0, 0.0, up], [sa * up, -ca * up, 0.0]];
            for (col, v) in columns.iter().enumerate() {
                for row in 0..3 {
                    t[(row, col)] = v[row];
                }
            }
            t
        })
        .collect();
    let (mut certified, mut solutions, mut unreachable) = (0, 0, 0);
    let mut times: Vec<f64> = targets
        .iter()
        .map(|t| {
            match prepared.solve_modulo_turns(t) {
                Ok((s, c)) => {
                    solutions += s.len();
                    certified += usize::from(c.certified);
                }
                Err(_) => unreachable += 1,
            }
            (0..3)
                .map(|_| {
                    let start = Instant::now();
                    black_box(prepared.solve_all(black_box(t)).ok());
                    start.elapsed().as_secs_f64() * 1e6
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let at = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
    eprintln!(
        "duj_ik_vertical_hand: 256 poses, certified {certified} (unreachable {unreachable}), {solutions} solutions; solve_all prepared median {:.2} µs, p90 {:.2}, p99 {:.2}, max {:.2}",
        at(0.5),
        at(0.9),
        at(0.99),
        at(1.0)
    );
    let mut group = c.benchmark_group("duj_ik_vertical_hand/generated");
    group.throughput(Throughput::Elements(targets.len() as u64));
    group.sample_size(10);
    group.bench_function("solve_all_prepared", |b| {
        b.iter(|| {
            for t in &targets {
                black_box(prepared.solve_all(black_box(t)).ok());
            }
        })
    });
    group.finish();
}

/// Every solution at home-like poses (generated robot, prepared solver): the stretched arm
/// with the wrist at `c5 c6 = 0` (q = 0, q2 = 30°, q2 = 90°) and the flipped wrist q5 = 90°,
/// singular configurations whose solutions are multiple roots (the complete solver's
/// singular regions, `kinematics::ik::complete`).
fn home_poses(c: &mut Criterion) {
    let robot = &robots::ArticulatedDuj;
    let prepared = PreparedSolver::new(robot).unwrap();
    let deg = PI / 180.0;
    let cases = [
        ("q_zero", [0.0; 6]),
        ("q2_30deg", [0.0, 30.0 * deg, 0.0, 0.0, 0.0, 0.0]),
        ("q2_90deg", [0.0, 90.0 * deg, 0.0, 0.0, 0.0, 0.0]),
        ("q5_90deg", [0.0, 0.0, 0.0, 0.0, 90.0 * deg, 0.0]),
    ];
    let mut group = c.benchmark_group("duj_ik_home_poses/generated");
    group.sample_size(10);
    for (name, q) in cases {
        let t = robot.fk_unchecked(&q);
        group.bench_function(format!("solve_all_prepared/{name}"), |b| {
            b.iter(|| black_box(prepared.solve_all(black_box(&t)).ok()))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
