//! The paper's cylindrical determinant grid end to end (Section 4.2: θ over 360° in 1° steps,
//! θ5 and θ6 over ±50° in 1° steps, 360 × 101 × 101 = 3,672,360 determinants), generated vs
//! interpreter, on all cores; and single-core determinant throughput.
//!
//! Reproduce: `cargo bench -p robots --bench scan`, then `python3 scripts/bench_table.py`.

use std::hint::black_box;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kinematics::Kinematics;
use kinematics::singularity::{AngleUnit, Grid, ScanOptions, scan};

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

criterion_group!(benches, bench_det_per_core, bench_grid);
criterion_main!(benches);
