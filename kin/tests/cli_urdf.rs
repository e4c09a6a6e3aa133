//! `--robot X.urdf` and `kin import`: the URDFs of `kinematics-schema/tests/data/urdf` (written
//! from the built-in tables with non-DH link frames, fixed joints and a side branch) give the
//! tables' FK and IK solution sets through the CLI; bad input gives one located error line.
//! The FK comparison runs 1,000 joint vectors per robot through one `kin fk --joints-file`
//! call per file.

mod common;

use common::{failure, json, kin, solutions, wrapped_distance};
use serde_json::Value;

fn urdf(stem: &str) -> String {
    format!(
        "{}/../kinematics-schema/tests/data/urdf/{stem}.urdf",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn toml(stem: &str) -> String {
    format!("{}/../robots/toml/{stem}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn pose(v: &Value) -> Vec<f64> {
    v["pose"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()))
        .collect()
}

fn lcg(s: &mut u64) -> f64 {
    *s = s
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

fn joints_text(q: &[f64]) -> String {
    q.iter()
        .map(|x| format!("{x:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

/// The URDFs of `kinematics-schema/tests/data/urdf` written from the built-in tables, and
/// each one's joint map. URDF's `mimic` follows one joint, so the coupled tables (J3 measured
/// from the horizontal) are written with the serial joint ROS-Industrial's URDFs have, whose
/// value is the DH angle of row 3: `J3 − J2` for the ABB IRB 2400 (abb_driver's
/// `J23_coupled`), `J2 + J3` for the FANUC arms (`J23_factor = 1`).
const ROUND_TRIP: [(&str, Coupling); 13] = [
    ("abb-irb120", Coupling::None),
    ("abb-irb2400", Coupling::J3MinusJ2),
    ("articulated-duj", Coupling::None),
    ("cartesian-duj", Coupling::None),
    ("fanuc-crx10ia", Coupling::J2PlusJ3),
    ("fanuc-lrmate200id", Coupling::J2PlusJ3),
    ("kuka-kr6-r900", Coupling::None),
    ("puma560", Coupling::None),
    ("tm5-700", Coupling::None),
    ("ur10e", Coupling::None),
    ("ur16e", Coupling::None),
    ("ur3e", Coupling::None),
    ("ur5e", Coupling::None),
];

#[derive(Clone, Copy)]
enum Coupling {
    None,
    J3MinusJ2,
    J2PlusJ3,
}

impl Coupling {
    /// The URDF's joint values for the table's `q`.
    fn urdf_joints(self, q: &[f64]) -> Vec<f64> {
        let mut u = q.to_vec();
        match self {
            Coupling::None => {}
            Coupling::J3MinusJ2 => u[2] = q[2] - q[1],
            Coupling::J2PlusJ3 => u[2] = q[1] + q[2],
        }
        u
    }
}

/// `kin fk --joints-file` with `--json`: one object per line.
fn fk_lines(robot: &[&str], file: &std::path::Path) -> Vec<Vec<f64>> {
    let mut args = vec!["fk"];
    args.extend(robot);
    args.extend(["--joints-file", file.to_str().unwrap(), "--json"]);
    let out = kin(&args);
    assert!(
        out.status.success(),
        "kin {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| pose(&serde_json::from_str(l).expect("one JSON object per line")))
        .collect()
}

/// Issue 11's round trip: for every built-in industrial robot (and the PUMA and two DUJ
/// robots), `kin fk --robot X.urdf` equals `kin fk --robot X.toml` to 1e-12 on 1,000 random
/// joint vectors (the coupled tables through their joint map).
#[test]
fn fk_on_the_urdf_equals_fk_on_the_table() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = 5u64;
    for (stem, coupling) in ROUND_TRIP {
        let u = urdf(stem);
        let t = toml(stem);
        let qs: Vec<Vec<f64>> = (0..1000)
            .map(|_| (0..6).map(|_| 3.0 * lcg(&mut s)).collect())
            .collect();
        let write = |name: &str, rows: &mut dyn Iterator<Item = Vec<f64>>| {
            let path = dir.path().join(name);
            let text: String = rows.map(|q| joints_text(&q) + "\n").collect();
            std::fs::write(&path, text).unwrap();
            path
        };
        let table_file = write(&format!("{stem}-table.txt"), &mut qs.iter().cloned());
        let urdf_file = write(
            &format!("{stem}-urdf.txt"),
            &mut qs.iter().map(|q| coupling.urdf_joints(q)),
        );
        let a = fk_lines(&["--robot", &u, "--tip", "tool0"], &urdf_file);
        let b = fk_lines(&["--robot", &t], &table_file);
        assert_eq!(a.len(), 1000, "{stem}");
        assert_eq!(b.len(), 1000, "{stem}");
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            let d = x
                .iter()
                .zip(y)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(d <= 1e-12, "{stem} at {}: {d:e}", joints_text(&qs[k]));
        }
    }
}

/// `kin ik --robot X.urdf --all` returns the table's complete sets (mapped through the joint
/// map of a coupled table), same count and same joint vectors, on poses of random
/// configurations of every robot of [`ROUND_TRIP`].
#[test]
fn ik_all_on_the_urdf_finds_the_tables_solution_sets() {
    let mut s = 9u64;
    for (stem, coupling) in ROUND_TRIP {
        if stem.contains("duj") {
            // A DUJ robot's complete solver needs the table's `[ik]` section, which a URDF
            // cannot carry (the import says so: `duj_import_says_the_ik_section_is_needed`).
            continue;
        }
        let u = urdf(stem);
        let t = toml(stem);
        for _ in 0..4 {
            let q: Vec<f64> = (0..6).map(|_| 2.5 * lcg(&mut s)).collect();
            let target = pose(&json(&[
                "fk",
                "--robot",
                &t,
                "-q",
                &joints_text(&q),
                "--json",
            ]));
            let p = joints_text(&target);
            let a = solutions(&json(&[
                "ik", "--robot", &u, "--tip", "tool0", "--pose", &p, "--all", "--json",
            ]));
            let b: Vec<Vec<f64>> = solutions(&json(&[
                "ik", "--robot", &t, "--pose", &p, "--all", "--json",
            ]))
            .iter()
            .map(|q| coupling.urdf_joints(q))
            .collect();
            assert_eq!(a.len(), b.len(), "{stem} at {}", joints_text(&q));
            assert!(!a.is_empty());
            let generating = coupling.urdf_joints(&q);
            assert!(
                a.iter().any(|x| wrapped_distance(x, &generating) < 1e-6),
                "{stem}: the generating configuration is missing"
            );
            for (x, y) in [(&a, &b), (&b, &a)] {
                for sol in x {
                    let nearest = y
                        .iter()
                        .map(|o| wrapped_distance(sol, o))
                        .fold(f64::MAX, f64::min);
                    assert!(nearest < 1e-6, "{stem}: {sol:?} unmatched");
                }
            }
        }
    }
}

/// The imported TOML of a DUJ robot says that its complete solver needs an `[ik]` section.
#[test]
fn duj_import_says_the_ik_section_is_needed() {
    let r = kin(&["import", &urdf("articulated-duj"), "--tip", "tool0"]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let text = String::from_utf8_lossy(&r.stdout);
    assert!(
        text.contains(
            "# Rows 4-8 are the paper's DUJ wrist (offset L = 0.0410 m): add an [ik] section"
        ),
        "{text}"
    );
    let r = kin(&["import", &urdf("ur5e"), "--tip", "tool0"]);
    assert!(!String::from_utf8_lossy(&r.stdout).contains("DUJ"));
}

#[test]
fn import_writes_a_toml_every_command_reads() {
    let dir = tempfile::tempdir().unwrap();
    for convention in ["modified", "standard"] {
        let out = dir.path().join(format!("ur5e-{convention}.toml"));
        let o = out.to_str().unwrap();
        let r = kin(&[
            "import",
            &urdf("ur5e"),
            "--tip",
            "tool0",
            "--convention",
            convention,
            "--out",
            o,
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let summary = String::from_utf8_lossy(&r.stderr);
        assert!(
            summary.contains("links world -> tool0, 6 joints"),
            "{summary}"
        );
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.contains(&format!("convention = \"{convention}\"")));
        assert!(text.contains("# Imported from URDF"));
        assert!(
            text.contains("limits = [-6.283185307179586, 6.283185307179586]"),
            "limits carried over"
        );
        let q = "0.3,-0.2,0.9,1.1,-0.4,0.25";
        let a = pose(&json(&["fk", "--robot", o, "-q", q, "--json"]));
        let b = pose(&json(&["fk", "--robot", "ur5e", "-q", q, "--json"]));
        let d = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(d <= 1e-12, "{convention}: {d:e}");
    }
    // Without --out the TOML goes to stdout.
    let r = kin(&["import", &urdf("puma560"), "--tip", "tool0"]);
    assert!(r.status.success());
    assert!(String::from_utf8_lossy(&r.stdout).contains("[[rows]]"));
}

#[test]
fn bad_urdf_input_gives_one_located_error() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.urdf");
    std::fs::write(
        &bad,
        "<robot name=\"b\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  <joint name=\"j\" type=\"floating\">\n    <parent link=\"a\"/><child link=\"b\"/>\n  </joint>\n</robot>\n",
    )
    .unwrap();
    let b = bad.to_str().unwrap();
    let e = failure(&["fk", "--robot", b, "-q", "0"]);
    assert!(e.contains("bad.urdf:4:3: joint `j` is floating"), "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    let e = failure(&["import", b]);
    assert!(e.contains("bad.urdf:4:3:"), "{e}");
    // The default tip is ambiguous in the test URDFs (a camera branch).
    let e = failure(&["fk", "--robot", &urdf("puma560"), "-q", "0,0,0,0,0,0"]);
    assert!(
        e.contains("leaf links (camera, tool0)") && e.contains("--tip"),
        "{e}"
    );
    let e = failure(&[
        "fk",
        "--robot",
        &urdf("puma560"),
        "--tip",
        "nowhere",
        "-q",
        "0,0,0,0,0,0",
    ]);
    assert!(e.contains("tip link `nowhere` is not declared"), "{e}");
    let e = failure(&[
        "fk",
        "--robot",
        "puma560",
        "--tip",
        "tool0",
        "-q",
        "0,0,0,0,0,0",
    ]);
    assert!(e.contains("not one"), "{e}");
    let e = failure(&["import", "/nonexistent/arm.urdf"]);
    assert!(e.contains("does not exist"), "{e}");
    let e = failure(&["fk", "--robot", "/nonexistent/arm.urdf", "-q", "0"]);
    assert!(e.contains("does not exist"), "{e}");
}

/// URDFs in the manufacturers' ROS layouts (ur_description, kuka_experimental: meshes,
/// inertials, a `base` branch, KUKA's -z/-x axes) against the built-in tables: FK to 1e-12 and
/// the same `ik --all` sets. From `base_link` the UR5e's poses are the table's turned by pi
/// about z (ur_description's base_link_inertia).
#[test]
fn manufacturer_layout_urdfs_match_the_builtin_tables() {
    let mut s = 21u64;
    for (file, base, builtin) in [
        ("ur5e-ros", "base_link_inertia", "ur5e"),
        ("kuka-kr6-r900-ros", "base_link", "kuka-kr6-r900"),
    ] {
        let u = urdf(file);
        let chain = ["--robot", u.as_str(), "--base", base, "--tip", "tool0"];
        for k in 0..40 {
            let q: Vec<f64> = (0..6).map(|_| 2.5 * lcg(&mut s)).collect();
            let qt = joints_text(&q);
            let mut args = vec!["fk"];
            args.extend(chain);
            args.extend(["-q", &qt, "--json"]);
            let a = pose(&json(&args));
            let b = pose(&json(&["fk", "--robot", builtin, "-q", &qt, "--json"]));
            let d = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(d <= 1e-12, "{file} at {qt}: {d:e}");
            if builtin == "ur5e" && k < 5 {
                let from_base_link = pose(&json(&[
                    "fk", "--robot", &u, "--tip", "tool0", "-q", &qt, "--json",
                ]));
                for (i, (x, y)) in from_base_link.iter().zip(&b).enumerate() {
                    let turned = if i < 8 { -y } else { *y };
                    assert!(
                        (x - turned).abs() <= 1e-12,
                        "{file} from base_link, entry {i}"
                    );
                }
            }
            if k < 4 {
                let p = joints_text(&b);
                let mut args = vec!["ik"];
                args.extend(chain);
                args.extend(["--pose", &p, "--all", "--json"]);
                let x = solutions(&json(&args));
                let y = solutions(&json(&[
                    "ik", "--robot", builtin, "--pose", &p, "--all", "--json",
                ]));
                assert_eq!(x.len(), y.len(), "{file}");
                for (m, n) in [(&x, &y), (&y, &x)] {
                    for sol in m {
                        let nearest = n
                            .iter()
                            .map(|o| wrapped_distance(sol, o))
                            .fold(f64::MAX, f64::min);
                        assert!(nearest < 1e-6, "{file}: {sol:?} unmatched");
                    }
                }
            }
        }
    }
}
