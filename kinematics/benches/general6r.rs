//! The general 6R solver (`kinematics::ik::general6r`): every solution of one pose, on a
//! seeded random generic 6R chain and on the FANUC CRX-10iA (special geometry: axes 2 ∥ 3,
//! solved through the perturbed variants). One iteration solves 64 seeded poses: divide the
//! reported time by 64 for the time per pose (criterion's throughput line gives poses/s).
//!
//! The group `general6r-per-pose` times each pose alone (`iter_custom`, wall clock) and prints
//! the median and the 99th percentile over every pose solved during its measurement: on a
//! shared machine the percentile includes the scheduler's preemptions (a 4 ms time slice).
//!
//! The group `general6r-generated` compares, in one run on the same poses, the solver whose
//! elimination `#[derive(Robot)]` generated at compile time with the interpreter's (prepared at
//! load time, `General6r::for_model`), per pose, on a generic 6R arm
//! (`tests/data/general6r-random.toml`) and the FANUC CRX-10iA; and the right-side
//! coefficient step alone: generated code, the interpreter's program, and the 9-point grid
//! evaluation it replaces.

use std::cell::RefCell;
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kinematics::Kinematics;
use kinematics::ik::general6r::General6r;
use kinematics::ik::geometric::{self, KinematicForm};
use kinematics::schema::classify::classify;
use kinematics::schema::general6r::Prepared6r;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// A generic 6R arm (no closed form): the derive generates its elimination.
#[derive(kinematics::Robot)]
#[robot(path = "../tests/data/general6r-random.toml")]
struct GeneralRandom;

type M3 = [[f64; 3]; 3];
type V3 = [f64; 3];

const POSES: usize = 64;

fn poses(form: &KinematicForm, seed: u64) -> Vec<(M3, V3)> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..POSES)
        .map(|_| {
            let u: [f64; 6] = core::array::from_fn(|_| rng.random_range(-PI..PI));
            geometric::forward(form, &u)
        })
        .collect()
}

/// A seeded generic chain: random unit axes, offsets in a 1 m cube, random tool rotation.
fn generic(seed: u64) -> KinematicForm {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut unit = || {
        let v: V3 = core::array::from_fn(|_| rng.random_range(-1.0..1.0));
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|x| x / n)
    };
    let h = core::array::from_fn(|_| unit());
    let mut rng = StdRng::seed_from_u64(seed + 1);
    let p = core::array::from_fn(|_| core::array::from_fn(|_| rng.random_range(-0.5..0.5)));
    let form = KinematicForm {
        h,
        p,
        r_6t: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };
    // Use a reachable pose's rotation as the tool rotation (any rotation will do).
    let (r, _) = geometric::forward(&form, &[0.3, 1.1, -0.7, 2.0, -1.3, 0.4]);
    KinematicForm { r_6t: r, ..form }
}

fn bench(c: &mut Criterion) {
    let crx = classify(robots::FanucCrx10ia.model())
        .chain
        .expect("the CRX is a simple chain")
        .kinematic_form()
        .expect("six revolute joints");
    let cases = [("random-generic-6r", generic(11)), ("fanuc-crx10ia", crx)];
    let mut group = c.benchmark_group("general6r");
    group.throughput(Throughput::Elements(POSES as u64));
    for (name, form) in cases {
        let solver = General6r::new(&form).expect("valid form");
        let targets = poses(&form, 21);
        group.bench_function(name, |b| {
            b.iter(|| {
                for (r, p) in &targets {
                    black_box(solver.solve(black_box(r), black_box(p)));
                }
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("general6r-per-pose");
    for (name, form) in [("random-generic-6r", generic(11)), ("fanuc-crx10ia", crx)] {
        let solver = General6r::new(&form).expect("valid form");
        let targets = poses(&form, 21);
        let times: RefCell<Vec<f64>> = RefCell::new(Vec::new());
        group.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                let mut times = times.borrow_mut();
                for k in 0..iters as usize {
                    let (r, p) = &targets[k % POSES];
                    let start = Instant::now();
                    black_box(solver.solve(black_box(r), black_box(p)));
                    let dt = start.elapsed();
                    total += dt;
                    times.push(dt.as_secs_f64() * 1e6);
                }
                total
            })
        });
        let mut t = times.into_inner();
        t.sort_by(f64::total_cmp);
        if !t.is_empty() {
            eprintln!(
                "general6r-per-pose/{name}: {} poses timed, median {:.1} µs, p90 {:.1} µs, p99 {:.1} µs",
                t.len(),
                t[t.len() / 2],
                t[t.len() * 9 / 10],
                t[t.len() * 99 / 100]
            );
        }
    }
    group.finish();
}

/// Times `solve` one pose at a time; prints the median and p99 (µs) and returns the median.
fn per_pose(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    solver: &General6r,
    targets: &[(M3, V3)],
) {
    let times: RefCell<Vec<f64>> = RefCell::new(Vec::new());
    group.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            let mut times = times.borrow_mut();
            for k in 0..iters as usize {
                let (r, p) = &targets[k % targets.len()];
                let start = Instant::now();
                black_box(solver.solve(black_box(r), black_box(p)));
                let dt = start.elapsed();
                total += dt;
                times.push(dt.as_secs_f64() * 1e6);
            }
            total
        })
    });
    let mut t = times.into_inner();
    t.sort_by(f64::total_cmp);
    if !t.is_empty() {
        eprintln!(
            "general6r-generated/{name}: {} poses timed, median {:.2} µs, p90 {:.2} µs, p99 {:.2} µs",
            t.len(),
            t[t.len() / 2],
            t[t.len() * 9 / 10],
            t[t.len() * 99 / 100]
        );
    }
}

fn bench_generated(c: &mut Criterion) {
    let robots: [(&str, &dyn Kinematics); 2] = [
        ("general6r-random", &GeneralRandom),
        ("fanuc-crx10ia", &robots::FanucCrx10ia),
    ];
    let mut group = c.benchmark_group("general6r-generated");
    for (name, robot) in robots {
        let generated = robot.general6r().expect("generated general 6R solver");
        assert!(generated.is_generated());
        let interpreted = General6r::for_model(robot.model()).expect("general 6R robot");
        let mut rng = StdRng::seed_from_u64(31);
        let targets: Vec<(M3, V3)> = (0..POSES)
            .map(|_| {
                let u: [f64; 6] = core::array::from_fn(|_| rng.random_range(-PI..PI));
                interpreted.fk(&u)
            })
            .collect();
        per_pose(
            &mut group,
            &format!("{name}/generated"),
            generated,
            &targets,
        );
        per_pose(
            &mut group,
            &format!("{name}/interpreted"),
            &interpreted,
            &targets,
        );
        // The right-side coefficients of the forward variant alone.
        group.bench_function(format!("{name}/right-side/generated"), |b| {
            b.iter(|| {
                for (r, p) in &targets {
                    black_box(generated.right_side(0, black_box(r), black_box(p)));
                }
            })
        });
        group.bench_function(format!("{name}/right-side/interpreted"), |b| {
            b.iter(|| {
                for (r, p) in &targets {
                    black_box(interpreted.right_side(0, black_box(r), black_box(p)));
                }
            })
        });
        let prepared = Prepared6r::for_model(robot.model()).expect("general 6R robot");
        let chain = prepared.variants[0].chain;
        group.bench_function(format!("{name}/right-side/grid-9-evaluations"), |b| {
            b.iter(|| {
                for (r, p) in &targets {
                    let ps = p.map(|v| v / prepared.scale);
                    let (_, pr, z) = chain.reduce_pose(black_box(r), &ps);
                    black_box(chain.right_side(&pr, &z));
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench, bench_generated);
criterion_main!(benches);
