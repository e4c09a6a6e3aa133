//! Every class of robot-file error is reported, all at once, with `file:line:column`.

use kinematics_schema::parse_str;

const GOOD: &str = r#"
[robot]
name = "two-link"
[parameters]
L = 0.5
[[joints]]
name = "q1"
kind = "revolute"
[[joints]]
name = "s"
kind = "prismatic"
limits = [0, 2]
[[rows]]
alpha = 0
a = 0
theta = "q1 + 90"
d = 0
[[rows]]
alpha = 90
a = "L"
theta = 0
d = "s"
"#;

fn errors(src: &str) -> Vec<String> {
    parse_str(src, "robot.toml")
        .expect_err("should be rejected")
        .items
        .iter()
        .map(ToString::to_string)
        .collect()
}

fn one(src: &str, needle: &str) -> String {
    let errs = errors(src);
    errs.iter()
        .find(|e| e.contains(needle))
        .unwrap_or_else(|| panic!("no error containing {needle:?} in {errs:#?}"))
        .clone()
}

#[test]
fn good_file_parses_in_si_units() {
    let m = parse_str(GOOD, "robot.toml").unwrap();
    assert_eq!(m.joints.len(), 2);
    assert!((m.rows[0].theta.constant - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert_eq!(m.rows[1].a.constant, 0.5);
    assert_eq!(m.rows[1].d.terms[0].joint, 1);
    assert_eq!(m.joints[1].limits.unwrap().max, 2.0);
}

#[test]
fn each_error_class_has_a_position() {
    let e = one(
        &GOOD.replace("[parameters]", "[parameters]\nbogus_key_table = 1\n[extra]"),
        "unknown key `extra`",
    );
    assert!(e.starts_with("robot.toml:6:2:"), "{e}");
    let e = one(
        &GOOD.replace("\"q1 + 90\"", "\"q1 + q9\""),
        "unknown name `q9`",
    );
    assert!(e.starts_with("robot.toml:16:15:"), "{e}");
    let e = one(
        &GOOD.replace("a = \"L\"", "a = \"q1\""),
        "revolute joint `q1` used in `a`",
    );
    assert!(e.starts_with("robot.toml:20:6:"), "{e}");
    one(
        &GOOD.replace("\"q1 + 90\"", "\"q1 + s\""),
        "prismatic joint `s` used in `theta`",
    );
    one(
        &GOOD.replace("d = \"s\"", "d = 0"),
        "joint `s` is declared but never used",
    );
    one(&GOOD.replace("\"q1 + 90\"", "\"q1 * q1\""), "nonlinear");
    one(
        &GOOD.replace("L = 0.5", "L = nan"),
        "must be a finite number",
    );
    one(
        &GOOD.replace("L = 0.5", "L = inf"),
        "must be a finite number",
    );
    one(
        &GOOD.replace("limits = [0, 2]", "limits = [2, 0]"),
        "min > max",
    );
    one(
        &GOOD.replace("name = \"s\"", "name = \"q1\""),
        "duplicate name `q1`",
    );
    one(&GOOD.replace("L = 0.5", "q1 = 0.5"), "duplicate name `q1`");
    one(
        &GOOD.replace(
            "name = \"two-link\"",
            "name = \"two-link\"\nconvention = \"dh2\"",
        ),
        "unknown convention `dh2`",
    );
    one(
        &GOOD.replace(
            "name = \"two-link\"",
            "name = \"two-link\"\nangle_unit = \"grad\"",
        ),
        "unknown angle unit `grad`",
    );
    one(
        &format!("{GOOD}\n[ik]\nforearm = \"9\"\narm = \"cartesian\"\nwrist = \"duj\"\n"),
        "row `9`, which does not exist",
    );
    one("[robot\nname = 1", "invalid TOML");
}

#[test]
fn all_problems_reported_together_sorted() {
    let bad = GOOD
        .replace("L = 0.5", "L = inf")
        .replace("\"q1 + 90\"", "\"q1 * q1\"")
        .replace("limits = [0, 2]", "limits = [2, 0]");
    let errs = errors(&bad);
    assert!(errs.len() >= 3, "{errs:#?}");
    let lines: Vec<usize> = errs
        .iter()
        .map(|e| e.split(':').nth(1).unwrap().parse().unwrap())
        .collect();
    assert!(
        lines.windows(2).all(|w| w[0] <= w[1]),
        "sorted by position: {errs:#?}"
    );
}

#[test]
fn ik_section_must_match_the_dh_rows() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../robots/toml/cylindrical2-duj.toml"
    );
    let good = std::fs::read_to_string(path).unwrap();
    assert!(parse_str(&good, "cyl2.toml").unwrap().ik.is_some());
    let bad = good
        .replace("whole = \"cylindrical2-duj\"", "")
        .replace("arm = \"cylindrical2\"", "arm = \"spherical\"");
    let e = one(&bad, "[ik] does not match the DH rows");
    assert!(e.contains("arm = \"spherical\""), "{e}");
}
