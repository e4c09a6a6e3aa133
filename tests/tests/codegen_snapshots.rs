//! Snapshots of the code `#[derive(Robot)]` generates for every robot in `robots/toml/`,
//! formatted with prettyplease. Review them like source: one `sin_cos` per joint variable,
//! no `* 1.0`, no `+ 0.0`, shared sub-expressions bound once.
//!
//! With `CI=true` a mismatch fails; accept intended changes with `INSTA_UPDATE=always`.

use std::path::Path;

use kinematics_codegen::{RobotSource, Target};

/// `cartesian-duj` -> `CartesianDuj`, as the robots crate names its types.
fn type_name(stem: &str) -> String {
    stem.split(['-', '_'])
        .map(|part| {
            let mut chars = part.chars();
            chars.next().map_or_else(String::new, |c| {
                c.to_ascii_uppercase().to_string() + chars.as_str()
            })
        })
        .collect()
}

fn generated_code(path: &Path) -> String {
    let model = kinematics_schema::parse_file(path).unwrap_or_else(|e| panic!("{e}"));
    let file_name = path.file_name().unwrap().to_string_lossy();
    let stem = path.file_stem().unwrap().to_string_lossy();
    let target = Target::new(
        syn::parse_str::<syn::Ident>(&type_name(&stem)).expect("identifier"),
        RobotSource::ManifestRelative(format!("toml/{file_name}")),
    );
    let tokens = kinematics_codegen::generate(&model, &target);
    let file: syn::File = syn::parse2(tokens).expect("generated code is a valid Rust file");
    prettyplease::unparse(&file)
}

#[test]
fn generated_code_per_robot() {
    insta::glob!("../../robots/toml", "*.toml", |path| {
        insta::assert_snapshot!(generated_code(path));
    });
}
