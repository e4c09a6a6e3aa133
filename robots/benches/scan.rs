//! The paper's cylindrical determinant grid end to end (Section 4.2: θ over 360° in 1° steps,
//! θ5 and θ6 over ±50° in 1° steps, 360 × 101 × 101 = 3,672,360 determinants), generated vs
//! interpreter, on all cores; and single-core determinant throughput.
//!
//! `scan-overhead/<robot>` puts the scan machinery's per-point cost next to the floor, on the
//! same grid in one run: a plain one-thread loop over the generated determinant (inherent
//! `det_array`, and through `&dyn Kinematics`), the same loop a row at a time through
//! `Kinematics::det_along` (the scan's evaluation without its bookkeeping: `scan-1-thread`
//! minus `row-loop` is the machinery's cost), the full `scan` (min/max, threshold list, sign
//! changes, histogram) on one thread and on two, each through `&dyn Kinematics` (as `kin scan`
//! calls it) and on the concrete generated type. `scan-overhead-cpu/<robot>` measures the
//! one-thread variants in thread CPU time, which a loaded machine does not stretch.
//!
//! Reproduce: `cargo bench -p robots --bench scan`, then `python3 scripts/bench_table.py`.

use std::hint::black_box;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

#[path = "support/cpu_time.rs"]
mod cpu_time;

use cpu_time::cpu_time;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kinematics::Kinematics;
use kinematics::singularity::{AngleUnit, Grid, ScanOptions, scan};
use rayon::ThreadPoolBuilder;

const VARY: &str = "theta=0:359:1,theta5=-50:50:1,theta6=-50:50:1";
const FIX: &str = "r=0.2,h=0.5";

fn bench_grid(c: &mut Criterion) {
    for name in ["cylindrical1-duj", "cylindrical2-duj"] {
        let builtin = robots::find(name).expect("built-in");
        let interpreted = builtin.interpreted();
        let grid = Grid::parse(builtin.generated.model(), VARY, FIX, AngleUnit::Degrees)
            .expect("valid grid");
        let mut group = c.benchmark_group(format!("scan-paper-grid/{name}"));
        group.sample_size(10);
        group.measurement_time(Duration::from_secs(4));
        group.throughput(Throughput::Elements(grid.len()));
        let impls: [(&str, &dyn Kinematics); 2] = [
            ("generated", builtin.generated),
            ("interpreter", &interpreted),
        ];
        for (label, robot) in impls {
            group.bench_function(label, |b| {
                b.iter(|| {
                    let r = scan(
                        robot,
                        &grid,
                        &ScanOptions::default(),
                        &|_| {},
                        &AtomicBool::new(false),
                    )
                    .expect("scan");
                    black_box(r.min)
                })
            });
        }
        group.finish();
    }
}

fn bench_det_per_core(c: &mut Criterion) {
    let builtin = robots::find("cylindrical1-duj").expect("built-in");
    let interpreted = builtin.interpreted();
    let qs: Vec<[f64; 6]> = (0..256)
        .map(|i| {
            let t = f64::from(i) * 0.0245;
            [0.5, t, 0.2 + t * 0.1, 0.3 * t, 0.8 * t.sin(), 0.8 * t.cos()]
        })
        .collect();
    let mut group = c.benchmark_group("det-per-core/cylindrical1-duj");
    group.throughput(Throughput::Elements(1));
    let impls: [(&str, &dyn Kinematics); 2] = [
        ("generated", builtin.generated),
        ("interpreter", &interpreted),
    ];
    for (label, robot) in impls {
        group.bench_function(label, |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % qs.len();
                black_box(robot.det_unchecked(black_box(&qs[i])))
            })
        });
    }
    group.finish();
}

/// The grid's joint vectors in index order, each passed to `det`; returns the smallest `|det|`
/// (so that nothing is optimised away). Three varied axes, last one fastest.
fn plain_loop(grid: &Grid, det: impl Fn(&[f64; 6]) -> f64) -> f64 {
    let axes = grid.axes();
    assert_eq!(axes.len(), 3, "the paper grid varies three joints");
    let mut q: [f64; 6] = grid
        .point(0)
        .expect("non-empty grid")
        .try_into()
        .expect("6 joints");
    let mut smallest = f64::INFINITY;
    for i in 0..axes[0].count {
        q[axes[0].joint] = axes[0].value(i);
        for j in 0..axes[1].count {
            q[axes[1].joint] = axes[1].value(j);
            for k in 0..axes[2].count {
                q[axes[2].joint] = axes[2].value(k);
                smallest = smallest.min(det(black_box(&q)).abs());
            }
        }
    }
    smallest
}

/// [`plain_loop`] a row of the last axis at a time through [`Kinematics::det_along`] (the
/// evaluation the scan does, without its bookkeeping): the smallest `|det|`.
fn row_loop<K: Kinematics + ?Sized>(robot: &K, grid: &Grid) -> f64 {
    let axes = grid.axes();
    assert_eq!(axes.len(), 3, "the paper grid varies three joints");
    let mut q = grid.point(0).expect("non-empty grid");
    let row: Vec<f64> = (0..axes[2].count).map(|k| axes[2].value(k)).collect();
    let mut dets = vec![0.0; row.len()];
    let mut smallest = f64::INFINITY;
    for i in 0..axes[0].count {
        q[axes[0].joint] = axes[0].value(i);
        for j in 0..axes[1].count {
            q[axes[1].joint] = axes[1].value(j);
            robot.det_along(black_box(&q), axes[2].joint, &row, &mut dets);
            smallest = dets.iter().fold(smallest, |m, d| m.min(d.abs()));
        }
    }
    smallest
}

fn scan_min<K: Kinematics + ?Sized>(robot: &K, grid: &Grid) -> f64 {
    scan(
        robot,
        grid,
        &ScanOptions::default(),
        &|_| {},
        &AtomicBool::new(false),
    )
    .expect("scan")
    .min
    .expect("non-empty")
    .value
}

/// The robot through `&dyn Kinematics` as `kin scan` gets it (`robots::find`): its vtable is
/// built in the `robots` crate, where the default [`Kinematics::det_along`] is compiled with
/// the generated `det_unchecked` inlined (the other joints' sines and cosines hoisted out of
/// the row). A vtable built here, in the bench crate, would call `det_unchecked` out of line.
fn as_kin_scan_calls_it(name: &str) -> &'static dyn Kinematics {
    robots::find(name).expect("built-in").generated
}

fn overhead_group<K: Kinematics>(c: &mut Criterion, robot: &'static K, det: fn(&[f64; 6]) -> f64) {
    let name = robot.model().name.clone();
    let dynamic = as_kin_scan_calls_it(&name);
    let grid = Grid::parse(robot.model(), VARY, FIX, AngleUnit::Degrees).expect("valid grid");
    let pools = [1, 2].map(|n| {
        ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .expect("thread pool")
    });
    let mut group = c.benchmark_group(format!("scan-overhead/{name}"));
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(3));
    group.throughput(Throughput::Elements(grid.len()));
    group.bench_function("plain-loop-inherent", |b| {
        b.iter(|| black_box(plain_loop(&grid, det)))
    });
    group.bench_function("plain-loop-dyn", |b| {
        b.iter(|| black_box(plain_loop(&grid, |q| dynamic.det_unchecked(q))))
    });
    group.bench_function("row-loop-dyn", |b| {
        b.iter(|| black_box(row_loop(dynamic, &grid)))
    });
    for (threads, pool) in [1, 2].iter().zip(&pools) {
        group.bench_function(format!("scan-{threads}-thread-dyn"), |b| {
            b.iter(|| pool.install(|| black_box(scan_min(dynamic, &grid))))
        });
        group.bench_function(format!("scan-{threads}-thread-static"), |b| {
            b.iter(|| pool.install(|| black_box(scan_min(robot, &grid))))
        });
    }
    group.finish();
}

/// The per-point cost of the scan machinery against the plain loop in CPU time (one thread
/// each), so that the ratio holds on a machine shared with other work.
fn overhead_cpu_group<K: Kinematics>(
    c: &mut Criterion,
    robot: &'static K,
    det: fn(&[f64; 6]) -> f64,
) {
    let name = robot.model().name.clone();
    let dynamic = as_kin_scan_calls_it(&name);
    let grid = Grid::parse(robot.model(), VARY, FIX, AngleUnit::Degrees).expect("valid grid");
    let pool = ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool");
    let mut group = c.benchmark_group(format!("scan-overhead-cpu/{name}"));
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(3));
    group.throughput(Throughput::Elements(grid.len()));
    group.bench_function("plain-loop-inherent", |b| {
        b.iter_custom(|iters| cpu_time(iters, || plain_loop(&grid, det)))
    });
    group.bench_function("plain-loop-dyn", |b| {
        b.iter_custom(|iters| cpu_time(iters, || plain_loop(&grid, |q| dynamic.det_unchecked(q))))
    });
    group.bench_function("row-loop-dyn", |b| {
        b.iter_custom(|iters| cpu_time(iters, || row_loop(dynamic, &grid)))
    });
    group.bench_function("scan-1-thread-dyn", |b| {
        b.iter_custom(|iters| cpu_time(iters, || pool.install(|| scan_min(dynamic, &grid))))
    });
    group.bench_function("scan-1-thread-static", |b| {
        b.iter_custom(|iters| cpu_time(iters, || pool.install(|| scan_min(robot, &grid))))
    });
    group.finish();
}

fn bench_overhead(c: &mut Criterion) {
    overhead_cpu_group(
        c,
        &robots::Cylindrical1Duj,
        robots::Cylindrical1Duj::det_array,
    );
    overhead_cpu_group(
        c,
        &robots::Cylindrical2Duj,
        robots::Cylindrical2Duj::det_array,
    );
    overhead_group(
        c,
        &robots::Cylindrical1Duj,
        robots::Cylindrical1Duj::det_array,
    );
    overhead_group(
        c,
        &robots::Cylindrical2Duj,
        robots::Cylindrical2Duj::det_array,
    );
}

criterion_group!(benches, bench_det_per_core, bench_grid, bench_overhead);
criterion_main!(benches);
