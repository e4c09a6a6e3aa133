//! `kin ik --all --json` carries the answer's completeness statement (`"complete"`): the
//! general 6R elimination's certificate, certified for the closed forms, not certified for the
//! numeric search; the JSON contract is only extended (the nearest solution prints no such
//! field).

mod common;

use common::{json, solutions, wrapped_distance};

const POSE: [&str; 4] = ["--xyz", "0.5,0.2,0.4", "--rpy", "0.3,2.0,0.1"];

fn ik(robot: &str, all: bool) -> serde_json::Value {
    let mut args = vec!["ik", "--robot", robot, "--json"];
    args.extend(POSE);
    if all {
        args.push("--all");
    }
    json(&args)
}

#[test]
fn general_6r_answers_say_whether_they_are_complete() {
    let v = ik("fanuc-crx10ia", true);
    let complete = &v["complete"];
    let certified = complete["certified"].as_bool().expect("a boolean");
    let reasons = complete["reasons"].as_array().expect("a list");
    assert_eq!(certified, reasons.is_empty(), "{complete}");
    let solutions = v["solutions"].as_array().unwrap();
    assert!(!solutions.is_empty());
    for s in solutions {
        assert_eq!(s["method"], "general-6r");
        assert!(s["position_error"].as_f64().unwrap() < 1e-9);
    }
    // The older fields are unchanged.
    assert!(v["robot"].is_string() && v["pose"].is_array());
}

#[test]
fn every_all_answer_has_a_completeness_statement() {
    // A closed form is complete for its structure.
    let v = ik("puma560", true);
    assert_eq!(v["complete"]["certified"], true, "{v}");
    assert_eq!(v["complete"]["reasons"].as_array().unwrap().len(), 0);
    // The paper's iteration alone is not certified; the DUJ complete solver answers instead.
    let v = json(&[
        "ik",
        "--robot",
        "articulated-duj",
        "--xyz",
        "1.2,0.3,0.4",
        "--rpy",
        "10,20,30",
        "--deg",
        "--all",
        "--json",
    ]);
    assert!(v["complete"]["certified"].is_boolean(), "{v}");
    // The nearest solution carries no statement.
    assert!(ik("fanuc-crx10ia", false).get("complete").is_none());
}

/// A robot only the many-start search can solve says its answer is not certified.
#[test]
fn numeric_answers_are_not_certified() {
    let urdf = format!(
        "{}/../kinematics-schema/tests/data/urdf/articulated-duj.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    let v = json(&[
        "ik",
        "--robot",
        &urdf,
        "--tip",
        "tool0",
        "--xyz",
        "1.2,0.3,0.4",
        "--rpy",
        "10,20,30",
        "--deg",
        "--all",
        "--json",
    ]);
    assert_eq!(v["complete"]["certified"], false, "{v}");
    let reason = v["complete"]["reasons"][0].as_str().unwrap();
    assert!(reason.contains("many-start numeric search"), "{reason}");
}

/// The pose `kin fk` prints for `joints`, as the 16 numbers `--pose` takes.
fn pose_of(robot: &str, joints: &str) -> String {
    let v = json(&["fk", "--robot", robot, "--joints", joints, "--json"]);
    v["pose"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|row| row.as_array().unwrap().iter().map(|x| x.to_string()))
        .collect::<Vec<_>>()
        .join(",")
}

/// Home poses (every joint at 0) are singular configurations on these robots; the command
/// line must return the home configuration itself, each solution once, and say why the set
/// is not certified (solutions merging), not hit a box cap or list near-copies.
#[test]
fn home_poses_say_that_solutions_merge_there() {
    for robot in ["articulated-duj", "fanuc-crx10ia"] {
        let pose = pose_of(robot, "0,0,0,0,0,0");
        let v = json(&[
            "ik",
            "--robot",
            robot,
            "--pose",
            &pose,
            "--all",
            "--one-per-turn",
            "--json",
        ]);
        let joints = solutions(&v);
        assert!(
            joints.iter().any(|q| wrapped_distance(q, &[0.0; 6]) < 1e-6),
            "{robot}: the home configuration is missing: {joints:?}"
        );
        for (i, a) in joints.iter().enumerate() {
            for b in &joints[i + 1..] {
                assert!(
                    wrapped_distance(a, b) > 1e-3,
                    "{robot}: near-copies {a:?} and {b:?}"
                );
            }
        }
        let complete = &v["complete"];
        assert_eq!(complete["certified"], false, "{robot}: {complete}");
        let reasons: Vec<&str> = complete["reasons"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_str().unwrap())
            .collect();
        assert!(
            reasons.iter().any(|r| r.contains("singular")),
            "{robot}: {reasons:?}"
        );
        assert!(
            !reasons.iter().any(|r| r.contains("cap")),
            "{robot}: {reasons:?}"
        );
    }
}

/// Poses with the hand's y axis vertical (`--rpy ±90,0,a`: roll ±90° turns y onto ±z, up to
/// the 6e-17 of `cos(π/2)`), the usual orientation of a task written in world axes: `--all`
/// must say the set is certified, and every solution must reproduce the commanded pose
/// through `kin fk`.
#[test]
fn vertical_hand_axis_answers_are_certified() {
    for rpy in ["90,0,37", "-90,0,120"] {
        let v = json(&[
            "ik",
            "--robot",
            "articulated-duj",
            "--xyz",
            "0.9,0.3,0.4",
            "--rpy",
            rpy,
            "--deg",
            "--all",
            "--json",
        ]);
        assert_eq!(v["complete"]["certified"], true, "{rpy}: {}", v["complete"]);
        let target: Vec<f64> = v["pose"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|row| row.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
            .collect();
        let joints = solutions(&v);
        assert!(joints.len() >= 8, "{rpy}: {} solutions", joints.len());
        for q in &joints {
            let text: Vec<String> = q.iter().map(|x| x.to_string()).collect();
            let pose: Vec<f64> = pose_of("articulated-duj", &text.join(","))
                .split(',')
                .map(|x| x.parse().unwrap())
                .collect();
            let err = pose
                .iter()
                .zip(&target)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(err < 1e-9, "{rpy}: {q:?} misses the pose by {err}");
        }
    }
}
