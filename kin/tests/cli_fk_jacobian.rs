//! `kin robots`, `kin fk`, `kin jacobian`: output shape, JSON contract, and every bad-input
//! case giving a one-line error and a non-zero exit.

use std::process::{Command, Output};

use serde_json::Value;

fn kin(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kin"))
        .args(args)
        .output()
        .expect("run kin")
}

fn json(args: &[&str]) -> Value {
    let out = kin(args);
    assert!(out.status.success(), "kin {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn failure(args: &[&str]) -> String {
    let out = kin(args);
    assert!(!out.status.success(), "kin {args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(err.starts_with("error: "), "stderr: {err}");
    err
}

fn toml_path(name: &str) -> String {
    format!("{}/../robots/toml/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn robots_lists_every_builtin() {
    let out = kin(&["robots"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for name in robots::names() {
        assert!(text.contains(name), "missing {name}");
    }
    let list = json(&["robots", "--json"]);
    let list = list.as_array().unwrap();
    assert_eq!(list.len(), robots::BUILTIN.len());
    let puma = list.iter().find(|r| r["name"] == "puma560").unwrap();
    assert_eq!(puma["dof"], 6);
}

#[test]
fn fk_json_contract() {
    let v = json(&["fk", "--robot", "puma560", "--joints", "0,0,0,0,0,0", "--json"]);
    assert_eq!(v["robot"], "puma560");
    assert_eq!(v["joints"].as_array().unwrap().len(), 6);
    let pose = v["pose"].as_array().unwrap();
    assert_eq!(pose.len(), 4);
    // Craig's home pose: p = (a2 + a3, d3, -d4).
    let p: Vec<f64> = (0..3).map(|i| pose[i][3].as_f64().unwrap()).collect();
    for (got, want) in p.iter().zip([0.45212, 0.14909, -0.43307]) {
        assert!((got - want).abs() < 1e-12);
    }
    assert_eq!(pose[3], serde_json::json!([0.0, 0.0, 0.0, 1.0]));
}

#[test]
fn fk_degrees_and_interpreter_agree_with_generated() {
    let rad = json(&["fk", "-r", "articulated-duj", "-q", "0.1,-0.2,0.3,0.4,0.5,-0.6", "--json"]);
    let deg_args = ["0.1", "-0.2", "0.3", "0.4", "0.5", "-0.6"]
        .iter()
        .map(|x| x.parse::<f64>().unwrap().to_degrees().to_string())
        .collect::<Vec<_>>()
        .join(",");
    let deg = json(&["fk", "-r", "articulated-duj", "-q", &deg_args, "--deg", "--json"]);
    let interp = json(&["fk", "-r", "articulated-duj", "--interpreted", "-q", "0.1,-0.2,0.3,0.4,0.5,-0.6", "--json"]);
    let path = json(&["fk", "-r", &toml_path("articulated-duj"), "-q", "0.1,-0.2,0.3,0.4,0.5,-0.6", "--json"]);
    for other in [&deg, &interp, &path] {
        for r in 0..4 {
            for c in 0..4 {
                let a = rad["pose"][r][c].as_f64().unwrap();
                let b = other["pose"][r][c].as_f64().unwrap();
                assert!((a - b).abs() < 1e-12);
            }
        }
        // Joints are always reported in radians.
        assert!((other["joints"][0].as_f64().unwrap() - 0.1).abs() < 1e-12);
    }
}

#[test]
fn jacobian_json_contract() {
    let v = json(&["jacobian", "-r", "cartesian-duj", "-q", "0.1,0.2,0.3,0.4,0.5,0.6", "--json"]);
    assert_eq!(v["robot"], "cartesian-duj");
    let j = v["jacobian"].as_array().unwrap();
    assert_eq!(j.len(), 6);
    assert!(j.iter().all(|row| row.as_array().unwrap().len() == 6));
    let expected = 4.0 * 0.5f64.cos() * 0.6f64.cos().powi(2);
    assert!((v["det"].as_f64().unwrap() - expected).abs() < 1e-12);
    // The wrist alone has a 6x3 Jacobian: det is null.
    let w = json(&["jacobian", "-r", "duj-wrist", "-q", "0.1,0.2,0.3", "--json"]);
    assert_eq!(w["jacobian"].as_array().unwrap()[0].as_array().unwrap().len(), 3);
    assert!(w["det"].is_null());
    let human = kin(&["jacobian", "-r", "duj-wrist", "-q", "0.1,0.2,0.3"]);
    assert!(String::from_utf8_lossy(&human.stdout).contains("not square"));
}

#[test]
fn bad_input_is_a_clear_error() {
    let e = failure(&["fk", "-r", "no-such-robot", "-q", "0"]);
    assert!(e.contains("unknown robot `no-such-robot`"), "{e}");
    let e = failure(&["fk", "-r", "puma560", "-q", "0,0,0"]);
    assert!(e.contains("has 6 joints") && e.contains("got 3"), "{e}");
    let e = failure(&["fk", "-r", "puma560", "-q", "0,0,x,0,0,0"]);
    assert!(e.contains("entry 3 (`x`) is not a number"), "{e}");
    let e = failure(&["fk", "-r", "puma560", "-q", "0,0,nan,0,0,0"]);
    assert!(e.contains("not finite"), "{e}");
    let e = failure(&["jacobian", "-r", "/nonexistent/robot.toml", "-q", "0"]);
    assert!(e.contains("does not exist"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[robot]\nname = \"x\"\nconvention = \"sideways\"\n").unwrap();
    let e = failure(&["fk", "-r", bad.to_str().unwrap(), "-q", "0"]);
    assert!(e.contains("bad.toml:3:14: unknown convention `sideways`"), "{e}");
}
