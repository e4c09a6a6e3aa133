//! Helpers shared by the unit tests of several modules.

use crate::DhRobot;

/// A built-in robot (`robots/toml/{name}.toml`) through the interpreter.
pub(crate) fn robot(name: &str) -> DhRobot {
    let path = format!("{}/../robots/toml/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    DhRobot::from_path(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{e}"))
}

/// Deterministic pseudo-random numbers in [-1, 1) (a 64-bit LCG).
pub(crate) fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}
