//! Singularity scans agree between the generated determinant and the interpreter's LU
//! determinant, on grids that cross singular surfaces but avoid exactly singular points
//! (where the sign of a rounding-noise determinant is arbitrary).

use std::sync::atomic::AtomicBool;

use kinematics::Kinematics;
use kinematics::singularity::{AngleUnit, Grid, ScanOptions, ScanResult, scan};

fn run(robot: &dyn Kinematics, grid: &Grid, opts: &ScanOptions) -> ScanResult {
    scan(robot, grid, opts, &|_| {}, &AtomicBool::new(false)).unwrap()
}

#[test]
fn generated_and_interpreted_scans_agree() {
    let cases = [
        (
            "cylindrical1-duj",
            "theta=0:350:25,theta5=-50:50:10,theta6=-50:50:10",
            "r=0.3,h=0.1,theta4=15",
        ),
        (
            "cylindrical2-duj",
            "r=0.05:0.95:0.1,theta5=-50:50:10,theta6=-50:50:10",
            "theta4=15",
        ),
        (
            "spherical-duj",
            "phi=-99:99:6,theta5=-50:50:10,theta6=-50:50:10",
            "r=0.4,theta4=20,theta=10",
        ),
        (
            "articulated-duj",
            "theta3=-2.95:3:0.5,theta5=-50:50:10",
            "theta2=3.9,theta4=57.8,theta6=36.6",
        ),
        (
            "puma560",
            "theta3=-177:180:6,theta5=-87:90:6",
            "theta2=20,theta4=10",
        ),
    ];
    for (name, vary, fix) in cases {
        let builtin = robots::find(name).unwrap();
        let interpreted = builtin.interpreted();
        let grid = Grid::parse(builtin.generated.model(), vary, fix, AngleUnit::Degrees).unwrap();
        let opts = ScanOptions {
            threshold: 0.01,
            max_listed: 50,
            ..ScanOptions::default()
        };
        let a = run(builtin.generated, &grid, &opts);
        let b = run(&interpreted, &grid, &opts);
        assert_eq!(a.points, grid.len(), "{name}");
        assert_eq!(a.points, b.points, "{name}");
        assert_eq!(a.below_threshold, b.below_threshold, "{name}");
        assert_eq!(a.sign_changes_per_axis, b.sign_changes_per_axis, "{name}");
        // Compare values, not argmin indices: the cylindrical determinants do not depend on θ,
        // so the argmin among exactly equal values is decided by rounding.
        for (x, y) in [(a.min, b.min), (a.max, b.max)] {
            let (x, y) = (x.unwrap().value, y.unwrap().value);
            assert!((x.abs() - y.abs()).abs() < 1e-12, "{name}: {x} vs {y}");
        }
        assert_eq!(a.below.len(), b.below.len(), "{name}");
        for (p, q) in a.below.iter().zip(&b.below) {
            assert!(
                (p.value.abs() - q.value.abs()).abs() < 1e-12,
                "{name}: {} vs {}",
                p.value,
                q.value
            );
        }
    }
}
