//! The derive used from a separate crate exactly as a user would, with strict lints.
#![deny(warnings, missing_docs)]

use kinematics::Kinematics;

/// A two-link planar arm.
#[derive(kinematics::Robot)]
#[robot(path = "ui/toml/valid.toml")]
pub struct Planar;

fn main() {
    assert_eq!(Planar::DOF, 2);
    assert_eq!(Planar::JOINT_NAMES, ["theta1", "theta2"]);
    let q = [0.3, -0.7];
    let m = Planar::fk_array(&q);
    // x = 0.5 cos(theta1), y = 0.5 sin(theta1) for the second frame's origin.
    assert!((m[3] - 0.5 * 0.3f64.cos()).abs() < 1e-15);
    assert!((m[7] - 0.5 * 0.3f64.sin()).abs() < 1e-15);
    let robot = Planar;
    assert_eq!(robot.name(), "ui-test");
    assert_eq!(robot.dof(), 2);
    assert!(robot.det_unchecked(&q).is_nan());
    assert!(robot.forearm_unchecked(&q).is_none());
    let j = robot.jacobian(&q).expect("2 joints");
    assert_eq!(j.ncols(), 2);
    assert_eq!(j[(5, 0)], 1.0);
}
