//! Code generation for `#[derive(Robot)]`: a validated DH model in, unrolled and
//! constant-folded Rust kinematics out.
//!
//! This is a small symbolic-numeric compiler, with no file access (the macro crate reads the
//! file and parses it with `kinematics-schema`):
//!
//! 1. [`chain`] multiplies the DH rows (and base/tool transforms) out as elementary motions in
//!    an [`expr::Dag`], a hash-consed expression graph whose constructors fold constants, drop
//!    zero terms and never multiply by ±1;
//! 2. [`trig`] computes one `sin_cos` per distinct joint-variable angle and applies constant
//!    offsets with the angle-sum identity, with multiples of 90° folded to exact 0/±1;
//! 3. [`jacobian`] builds the geometric Jacobian (the paper's Eq. 14, generalised) and
//!    [`determinant`] its determinant by memoised Laplace expansion over structural non-zeros,
//!    [`det_factor`] choosing the reference point and frames that make it cheapest and
//!    factoring block-triangular Jacobians (arm block · wrist block);
//! 4. [`general6r`] prepares the general 6R elimination of a chain without a closed form
//!    (left-side matrices as a `static`, right-side coefficients as straight-line code);
//! 5. [`emit`] writes each output set as a function body with one `let` per shared
//!    sub-expression, and [`items`] wraps the bodies in the inherent and
//!    `::kinematics::Kinematics` impls.
//!
//! Generated code refers to `::kinematics::{Kinematics, model, schema, nalgebra}`.

pub mod chain;
pub mod compile;
pub mod det_factor;
pub mod determinant;
pub mod emit;
pub mod expr;
pub mod general6r;
pub mod items;
pub mod jacobian;
pub mod plan;
pub mod trig;

pub use compile::{CompiledRobot, compile};
pub use emit::FnStats;
pub use items::{Generated, RobotStats};

use kinematics_schema::model::RobotModel;
use proc_macro2::{Ident, TokenStream};

/// Where the generated code finds the robot file for `include_str!`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RobotSource {
    /// A path relative to the user crate's `CARGO_MANIFEST_DIR`, as written in the attribute.
    ManifestRelative(String),
    /// An absolute path.
    Absolute(String),
}

impl RobotSource {
    /// The path as written (also the file name in runtime diagnostics).
    pub fn path(&self) -> &str {
        match self {
            RobotSource::ManifestRelative(p) | RobotSource::Absolute(p) => p,
        }
    }
}

/// The type the code is generated for.
#[derive(Clone)]
pub struct Target {
    /// The type's name.
    pub ident: Ident,
    /// The type's generics (usually none).
    pub generics: syn::Generics,
    /// The robot file.
    pub source: RobotSource,
    /// The TOML text the generated `TOML_SOURCE` holds when the robot file is not itself TOML
    /// (a URDF imported at compile time); `None`: the file's own text, by `include_str!`.
    pub toml_text: Option<String>,
}

impl Target {
    /// A non-generic type `ident` described by `source`.
    pub fn new(ident: Ident, source: RobotSource) -> Self {
        Target {
            ident,
            generics: syn::Generics::default(),
            source,
            toml_text: None,
        }
    }
}

/// Generates the inherent impl (constants, `fk_array`, `jacobian_array`, `det_array`,
/// `forearm_array`, `wrist_array`) and the `::kinematics::Kinematics` impl for `target`.
pub fn generate(model: &RobotModel, target: &Target) -> TokenStream {
    items::generate(model, target).tokens
}
