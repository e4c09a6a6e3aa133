//! Checks on the formatted generated code: folding really happened (no `* 1.0`, no `+ 0.0`,
//! no `cos(pi/2)` residue) and each joint variable gets exactly one `sin_cos`.

mod common;

use common::*;
use kinematics_codegen::{RobotSource, Target};
use kinematics_schema::model::JointKind;
use proc_macro2::Span;

fn formatted(model: &kinematics_schema::model::RobotModel) -> String {
    let target = Target::new(
        proc_macro2::Ident::new("Robot", Span::call_site()),
        RobotSource::ManifestRelative("robot.toml".into()),
    );
    let tokens = kinematics_codegen::generate(model, &target);
    let file = syn::parse2::<syn::File>(tokens).expect("generated code parses as a file");
    prettyplease::unparse(&file)
}

/// The source text of one generated `pub fn`.
fn function<'a>(code: &'a str, name: &str) -> &'a str {
    let start = code
        .find(&format!("pub fn {name}("))
        .unwrap_or_else(|| panic!("no fn {name}"));
    let rest = &code[start..];
    let end = rest.find("\n    }\n").expect("end of fn");
    &rest[..end]
}

/// Literal-folding residue: multiplications by 0/±1, additions of 0, tiny cos(pi/2) constants.
fn residue(code: &str) -> Vec<String> {
    let value = |tok: &str| -> Option<f64> {
        tok.trim_matches(|c| matches!(c, '(' | ')' | '[' | ']'))
            .trim_end_matches([',', ';', ')', ']'])
            .parse()
            .ok()
    };
    let ends_expression = |tok: &str| tok.ends_with(',') || tok.ends_with(';');
    let tokens: Vec<&str> = code.split_whitespace().collect();
    let mut found = Vec::new();
    for w in tokens.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (va, vb) = (value(a), value(b));
        let unit_or_zero = |v: Option<f64>| matches!(v, Some(x) if x == 0.0 || x.abs() == 1.0);
        // `* (1.0 + x)`: the literal opens a parenthesised sum, a summand, not a factor.
        if matches!(a, "*" | "/") && unit_or_zero(vb) && !b.starts_with('(') {
            found.push(format!("{a} {b}"));
        }
        if matches!(a, "+" | "-") && vb == Some(0.0) {
            found.push(format!("{a} {b}"));
        }
        // A literal closing a parenthesised sum (`(x - 1.0) * y`) is a summand, not a
        // factor; `(x * 1.0) * y` is still caught by the `* 1.0` rule above.
        if !ends_expression(a)
            && !a.ends_with(')')
            && (unit_or_zero(va) && b == "*" || va == Some(0.0) && matches!(b, "+" | "-"))
        {
            found.push(format!("{a} {b}"));
        }
        if let Some(v) = vb
            && v != 0.0
            && v.abs() < 1e-12
        {
            found.push(format!("tiny literal {b}"));
        }
    }
    found
}

#[test]
fn residue_detector_detects() {
    assert_eq!(residue("let t = x * 1.0 + y;").len(), 1);
    assert_eq!(residue("let t = (x + 0.0);").len(), 1);
    assert_eq!(residue("let t = 1.0 * x;").len(), 1);
    assert_eq!(residue("let t = 0.000000000000000061 * x;").len(), 1);
    assert!(residue("let t = 0.041 * x - 1.5;").is_empty());
    assert!(residue("let t = (x - 1.0) * y;").is_empty());
    assert_eq!(residue("let t = (x * 1.0) * y;").len(), 1);
    assert!(residue("let t = y * (1.0 + x);").is_empty());
    assert_eq!(residue("let t = y * (1.0 * x);").len(), 1);
}

#[test]
fn no_folding_residue_in_any_robot() {
    let mut all = workspace_robots();
    all.push(("exotic-standard".into(), exotic_standard()));
    all.push(("exotic-modified".into(), exotic_modified()));
    for (name, model) in all {
        let code = formatted(&model);
        for f in [
            "fk_array",
            "jacobian_array",
            "det_array",
            "forearm_array",
            "wrist_array",
        ] {
            if let Some(start) = code.find(&format!("pub fn {f}(")) {
                let body = function(&code[start..], f);
                let found = residue(body);
                assert!(found.is_empty(), "{name}::{f}: {found:?}\n{body}");
            }
        }
        // Every joint's sine and cosine come from the crate's inlinable `sin_cos`.
        assert!(
            !code.contains(".sin_cos()"),
            "{name}: a library sin_cos call"
        );
    }
}

/// How the generated code calls `sin_cos` (the crate's inlinable one).
const SIN_COS: &str = "::kinematics::trig::sin_cos(";

#[test]
fn one_sin_cos_per_joint_variable() {
    for (name, model) in workspace_robots() {
        let code = formatted(&model);
        let revolute = model
            .joints
            .iter()
            .filter(|j| j.kind == JointKind::Revolute)
            .count();
        let fk = function(&code, "fk_array");
        let calls = fk.matches(SIN_COS).count();
        let lone = fk.matches(".sin()").count() + fk.matches(".cos()").count();
        // Paper robots: every revolute variable enters FK through both sin and cos, alone.
        assert_eq!(
            calls, revolute,
            "{name}: {calls} sin_cos for {revolute} revolute joints\n{fk}"
        );
        assert_eq!(lone, 0, "{name}\n{fk}");
        // A variable that enters some angle alone gets its own binding; one that enters only
        // composite angles (a coupled J3 as `J2 + J3`) shares the composite's.
        let alone = |index: usize| {
            model.rows.iter().any(|row| {
                [&row.alpha, &row.theta]
                    .iter()
                    .any(|angle| matches!(angle.terms.as_slice(), [t] if t.joint == index && t.coeff.abs() == 1.0))
            })
        };
        for (index, j) in model.joints.iter().enumerate() {
            if j.kind != JointKind::Revolute || !alone(index) {
                continue;
            }
            let call = format!("let (s_{0}, c_{0}) = {SIN_COS}q[", j.name);
            assert_eq!(fk.matches(&call).count(), 1, "{name}: {call}");
        }
        // The Jacobian has no trig of its own beyond the same one-per-variable set.
        let jac = function(&code, "jacobian_array");
        assert!(jac.matches(SIN_COS).count() <= revolute, "{name}");
    }
}

#[test]
fn composite_angles_get_their_own_sin_cos() {
    let code = formatted(&exotic_standard());
    let fk = function(&code, "fk_array");
    // j0, j2, j3 alone; j2 + j3 together; 2 * j5.
    assert!(
        fk.contains("let (s_j2_j3, c_j2_j3) = ::kinematics::trig::sin_cos((q[2] + q[3]));"),
        "{fk}"
    );
    assert!(
        fk.contains("::kinematics::trig::sin_cos((2.0 * q[5]))"),
        "{fk}"
    );
}

#[test]
fn print_puma560_stats() {
    let (_, model) = workspace_robots()
        .into_iter()
        .find(|(n, _)| n == "puma560")
        .expect("puma560.toml");
    let target = Target::new(
        proc_macro2::Ident::new("Puma560", Span::call_site()),
        RobotSource::ManifestRelative("toml/puma560.toml".into()),
    );
    let generated = kinematics_codegen::items::generate(&model, &target);
    let fk = generated.stats.fk;
    assert_eq!(fk.sin_cos, 6);
    assert_eq!(fk.lone_trig, 0);
    println!("puma560 fk: {fk:?}");
    println!("puma560 jacobian: {:?}", generated.stats.jacobian);
    println!("puma560 det: {:?}", generated.stats.det);
}

#[test]
#[ignore = "prints generated code; run with --ignored --nocapture"]
fn dump_generated() {
    let wanted = std::env::var("ROBOT").unwrap_or_else(|_| "puma560".into());
    for (name, model) in workspace_robots() {
        if name == wanted {
            println!("{}", formatted(&model));
        }
    }
}
