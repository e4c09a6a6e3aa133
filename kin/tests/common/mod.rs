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
