//! Shared helpers for the workspace's integration tests: seeded random configurations and
//! robot loading, so every test draws its samples the same way.

use kinematics::model::{JointKind, RobotModel};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// Largest joint difference of `a` and `b`, each taken modulo 2π (so `π` and `−π` are the
/// same angle): the tests' distance between two joint vectors of revolute joints.
pub fn wrapped_distance(a: &[f64], b: &[f64]) -> f64 {
    use std::f64::consts::TAU;
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = (x - y).rem_euclid(TAU);
            d.min(TAU - d)
        })
        .fold(0.0, f64::max)
}

/// A seeded RNG (tests are deterministic).
pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

/// A random joint vector: revolute joints uniform in [-π, π]; prismatic joints uniform in
/// [0.2, 1.2] m when limited below by 0 (the paper's r ≥ 0), else in [-1, 1] m.
pub fn random_q(model: &RobotModel, rng: &mut StdRng) -> Vec<f64> {
    model
        .joints
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            JointKind::Prismatic => {
                if j.limits.is_some_and(|l| l.min >= 0.0) {
                    rng.random_range(0.2..1.2)
                } else {
                    rng.random_range(-1.0..1.0)
                }
            }
        })
        .collect()
}

/// Path of a built-in robot's TOML file.
pub fn robot_toml_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../robots/toml")
        .join(format!("{name}.toml"))
}
