//! Helpers shared by the `kinematics` integration tests: the built-in robots, the reference
//! data, and the random configurations the IK tests draw their poses from.

#![allow(
    dead_code,
    reason = "each test file is its own crate and uses only some of these helpers"
)]

use kinematics::ik::numeric::SplitMix64;
use kinematics::ik::wrap_angle;
use kinematics::model::JointKind;
use kinematics::{DhRobot, Kinematics};
use rand::Rng;
use rand::rngs::StdRng;

/// Path of a built-in robot's TOML file.
pub fn robot_path(name: &str) -> String {
    format!("{}/../robots/toml/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// A built-in robot through the interpreter.
pub fn robot(name: &str) -> DhRobot {
    DhRobot::from_path(std::path::Path::new(&robot_path(name))).unwrap_or_else(|e| panic!("{e}"))
}

/// The independently computed reference data of the paper robots.
pub fn reference() -> serde_json::Value {
    let path = format!(
        "{}/../tests/data/paper-robots.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Reference name -> our robot name.
pub const PAPER_ROBOTS: [(&str, &str); 5] = [
    ("cartesian", "cartesian-duj"),
    ("cyl1", "cylindrical1-duj"),
    ("cyl2", "cylindrical2-duj"),
    ("spherical", "spherical-duj"),
    ("articulated", "articulated-duj"),
];

/// The five DUJ manipulators of the paper.
pub const DUJ_ROBOTS: [&str; 5] = [
    "cartesian-duj",
    "cylindrical1-duj",
    "cylindrical2-duj",
    "spherical-duj",
    "articulated-duj",
];

/// A random Table-1 configuration: arm joints uniform (prismatic `r` in [0.2, 1.5] m, other
/// prismatic joints in [-1, 1] m), θ4 uniform, θ5 and θ6 within ±`wrist_limit_deg`.
pub fn random_q(robot: &DhRobot, rng: &mut StdRng, wrist_limit_deg: f64) -> Vec<f64> {
    let pi = std::f64::consts::PI;
    let lim = wrist_limit_deg.to_radians();
    robot
        .model()
        .joints
        .iter()
        .map(|j| match (j.kind, j.name.as_str()) {
            (JointKind::Prismatic, "r") => rng.random_range(0.2..1.5),
            (JointKind::Prismatic, _) => rng.random_range(-1.0..1.0),
            (JointKind::Revolute, "theta5" | "theta6") => rng.random_range(-lim..lim),
            (JointKind::Revolute, _) => rng.random_range(-pi..pi),
        })
        .collect()
}

/// One uniform draw a joint, in joint order: prismatic joints in `prismatic`, revolute joints in
/// `revolute` (each `(lo, hi)`).
pub fn uniform_q(
    robot: &dyn Kinematics,
    rng: &mut SplitMix64,
    prismatic: (f64, f64),
    revolute: (f64, f64),
) -> Vec<f64> {
    robot
        .model()
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Prismatic => rng.uniform(prismatic.0, prismatic.1),
            JointKind::Revolute => rng.uniform(revolute.0, revolute.1),
        })
        .collect()
}

/// Largest joint difference, revolute joints compared modulo 2π.
pub fn max_diff(robot: &dyn Kinematics, a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(&robot.model().joints)
        .map(|((x, y), j)| match j.kind {
            JointKind::Revolute => wrap_angle(x - y).abs(),
            JointKind::Prismatic => (x - y).abs(),
        })
        .fold(0.0, f64::max)
}
