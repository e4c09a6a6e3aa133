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

/// A robot whose `det_along` is the point-by-point loop over `det_unchecked` (no hoisting):
/// the reference the generated robots' `det_along` must reproduce bit for bit.
struct PointByPoint(&'static dyn Kinematics);

impl Kinematics for PointByPoint {
    fn model(&self) -> &kinematics::model::RobotModel {
        self.0.model()
    }
    fn fk_unchecked(&self, q: &[f64]) -> kinematics::nalgebra::Matrix4<f64> {
        self.0.fk_unchecked(q)
    }
    fn jacobian_unchecked(&self, q: &[f64], out: &mut [f64]) {
        self.0.jacobian_unchecked(q, out)
    }
    fn det_unchecked(&self, q: &[f64]) -> f64 {
        self.0.det_unchecked(q)
    }
    fn forearm_unchecked(&self, q: &[f64]) -> Option<kinematics::nalgebra::Matrix4<f64>> {
        self.0.forearm_unchecked(q)
    }
    fn wrist_unchecked(&self, q: &[f64]) -> Option<kinematics::nalgebra::Matrix4<f64>> {
        self.0.wrist_unchecked(q)
    }
    fn det_along(&self, q: &[f64], joint: usize, values: &[f64], out: &mut [f64]) {
        let mut q = q.to_vec();
        for (o, &v) in out.iter_mut().zip(values) {
            q[joint] = v;
            *o = self.0.det_unchecked(&q);
        }
    }
}

#[test]
fn det_along_is_det_unchecked_bit_for_bit_on_every_builtin() {
    for name in robots::names() {
        let robot = robots::find(name).unwrap().generated;
        if robot.dof() != 6 {
            continue;
        }
        let values: Vec<f64> = (0..37).map(|t| -3.0 + 0.17 * f64::from(t)).collect();
        for joint in 0..6 {
            let q: Vec<f64> = (0..6)
                .map(|j| 0.3 + 0.41 * j as f64 - 0.07 * joint as f64)
                .collect();
            let mut fast = vec![0.0; values.len()];
            let mut slow = vec![0.0; values.len()];
            robot.det_along(&q, joint, &values, &mut fast);
            PointByPoint(robot).det_along(&q, joint, &values, &mut slow);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&fast), bits(&slow), "{name}, joint {joint}");
        }
    }
}

/// The paper's cylindrical grid (Section 4.2) at 5° steps: the scan through the generated
/// robots' `det_along` gives exactly the result of the point-by-point determinants (counts,
/// histogram, sign changes, extremes and lists, every value bit for bit).
#[test]
fn paper_grid_scan_is_unchanged_by_the_row_evaluation() {
    for name in ["cylindrical1-duj", "cylindrical2-duj"] {
        let robot = robots::find(name).unwrap().generated;
        let grid = Grid::parse(
            robot.model(),
            "theta=0:355:5,theta5=-50:50:5,theta6=-50:50:5",
            "r=0.2,h=0.5",
            AngleUnit::Degrees,
        )
        .unwrap();
        let opts = ScanOptions {
            threshold: 1e-3,
            ..ScanOptions::default()
        };
        let fast = run(robot, &grid, &opts);
        let slow = run(&PointByPoint(robot), &grid, &opts);
        assert_eq!(fast.points, grid.len());
        assert_eq!(fast, slow, "{name}");
    }
}
