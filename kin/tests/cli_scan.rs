//! `kin scan` and `kin merge`: summary JSON, shards merged == one run, refinement, plots, and
//! bad input.

mod common;

use common::{failure, json};

const VARY: &str = "theta=0:350:10,theta5=-50:50:5,theta6=-50:50:5";

#[test]
fn cylindrical_scan_matches_errata_closed_form() {
    // ERRATA (independent): det = -4 r c5 c6^2 for Cylindrical II, independent of theta and theta4.
    let v = json(&[
        "scan",
        "-r",
        "cylindrical2-duj",
        "--vary",
        VARY,
        "--fix",
        "r=0.2,h=0.5",
        "--deg",
        "--json",
    ]);
    assert_eq!(v["points"], 36 * 21 * 21);
    let min = v["min"]["value"].as_f64().unwrap().abs();
    let c = 50f64.to_radians().cos();
    assert!(
        (min - 4.0 * 0.2 * c * c * c).abs() < 1e-12,
        "min |det| {min}"
    );
    assert_eq!(v["sign_changes"], 0);
    assert_eq!(v["below_threshold"], 0);
}

#[test]
fn shards_merge_to_the_single_run() {
    let dir = tempfile::tempdir().unwrap();
    let whole = json(&[
        "scan",
        "-r",
        "articulated-duj",
        "--vary",
        "theta3=-3:3:0.5,theta5=-50:50:10",
        "--fix",
        "theta2=3.9,theta4=57.8,theta6=36.6",
        "--deg",
        "--json",
    ]);
    let mut files = Vec::new();
    for k in 0..3 {
        let f = dir.path().join(format!("s{k}.json"));
        let shard = format!("{k}/3");
        json(&[
            "scan",
            "-r",
            "articulated-duj",
            "--vary",
            "theta3=-3:3:0.5,theta5=-50:50:10",
            "--fix",
            "theta2=3.9,theta4=57.8,theta6=36.6",
            "--deg",
            "--shard",
            &shard,
            "--out",
            f.to_str().unwrap(),
            "--json",
        ]);
        files.push(f.to_str().unwrap().to_string());
    }
    let mut args = vec!["merge", "--json"];
    args.extend(files.iter().map(String::as_str));
    let merged = json(&args);
    for key in [
        "points",
        "min",
        "max",
        "below_threshold",
        "below",
        "sign_changes",
        "sign_changes_per_axis",
        "histogram",
    ] {
        assert_eq!(merged[key], whole[key], "{key}");
    }
    assert!(
        whole["sign_changes"].as_u64().unwrap() > 0,
        "the elbow-side coupled singular surface is crossed"
    );
    // A missing shard is reported as incomplete, not silently merged.
    let partial = json(&["merge", "--json", &files[0], &files[2]]);
    assert_eq!(partial["complete"], false);
}

#[test]
fn refine_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("map.png");
    let v = json(&[
        "scan",
        "-r",
        "articulated-duj",
        "--vary",
        "theta3=-3:3:0.25,theta5=-50:50:5",
        "--fix",
        "theta2=3.9,theta4=57.8,theta6=36.6",
        "--deg",
        "--refine",
        "2",
        "--plot",
        png.to_str().unwrap(),
        "--json",
    ]);
    let s = v["singularities"].as_array().unwrap();
    assert!(!s.is_empty());
    for x in s {
        assert!(x["det"].as_f64().unwrap().abs() < 1e-12);
        assert_eq!(x["null_direction"].as_array().unwrap().len(), 6);
    }
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
}

#[test]
fn bad_scan_input() {
    for (args, needle) in [
        (
            vec!["scan", "-r", "cylindrical1-duj", "--vary", "thetaX=0:1:0.1"],
            "thetaX",
        ),
        (
            vec!["scan", "-r", "cylindrical1-duj", "--vary", "theta=0:1:0"],
            "step",
        ),
        (
            vec![
                "scan",
                "-r",
                "cylindrical1-duj",
                "--vary",
                "theta=0:1:0.1",
                "--measure",
                "volume",
            ],
            "volume",
        ),
        (
            vec![
                "scan",
                "-r",
                "cylindrical1-duj",
                "--vary",
                "theta=0:1:0.1",
                "--shard",
                "3/3",
                "--out",
                "/tmp/x.json",
            ],
            "3/3",
        ),
        (
            vec![
                "scan",
                "-r",
                "cylindrical1-duj",
                "--vary",
                "theta=0:1:0.1",
                "--shard",
                "0/3",
            ],
            "--out",
        ),
        (
            vec![
                "scan",
                "-r",
                "cylindrical1-duj",
                "--vary",
                "theta=0:1:0.1,theta5=0:1:0.5,theta6=0:1:0.5",
                "--plot",
                "/tmp/x.png",
            ],
            "two varied joints",
        ),
    ] {
        let err = failure(&args);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
