//! Running the `kin` binary from the CLI tests.

#![allow(dead_code, reason = "each test file uses a subset")]

use std::process::{Command, Output};

use serde_json::Value;

/// Runs `kin` with `args`.
pub fn kin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kin"))
        .args(args)
        .output()
        .expect("run kin")
}

/// Runs `kin`, which must succeed, and parses its stdout as JSON.
pub fn json(args: &[&str]) -> Value {
    let out = kin(args);
    assert!(
        out.status.success(),
        "kin {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

/// Runs `kin`, which must fail with an `error: ` line on stderr; returns stderr.
pub fn failure(args: &[&str]) -> String {
    let out = kin(args);
    assert!(!out.status.success(), "kin {args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(err.starts_with("error: "), "stderr: {err}");
    err
}

/// The `"joints"` of every entry of a `kin ik --json` answer's `"solutions"`.
pub fn solutions(v: &Value) -> Vec<Vec<f64>> {
    v["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            s["joints"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

/// Largest joint difference of `x` and `y`, each modulo 2π.
pub fn wrapped_distance(x: &[f64], y: &[f64]) -> f64 {
    use std::f64::consts::TAU;
    x.iter()
        .zip(y)
        .map(|(u, v)| {
            let d = (u - v).rem_euclid(TAU);
            d.min(TAU - d)
        })
        .fold(0.0, f64::max)
}
