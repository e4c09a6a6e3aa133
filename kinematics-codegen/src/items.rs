//! The generated items: an inherent impl with constants and fixed-size array functions, and
//! the `::kinematics::Kinematics` impl delegating to them.

use kinematics_schema::model::{JointKind, RobotModel};
use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::compile::{CompiledRobot, compile};
use crate::emit::{AngleNames, Body, FnStats, body, float_literal};
use crate::{RobotSource, Target};

/// Operation counts of every generated function of one robot.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RobotStats {
    /// `fk_array`.
    pub fk: FnStats,
    /// `jacobian_array`.
    pub jacobian: FnStats,
    /// `det_array` (6-joint robots).
    pub det: Option<FnStats>,
    /// `forearm_array` (with an `[ik]` section).
    pub forearm: Option<FnStats>,
    /// `wrist_array` (with an `[ik]` section).
    pub wrist: Option<FnStats>,
}

/// The generated tokens and their operation counts.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The items to splice in after the user's type.
    pub tokens: TokenStream,
    /// Operation counts per function.
    pub stats: RobotStats,
}

/// Lints the generated items must not trigger in a user's crate.
fn allow_attribute() -> TokenStream {
    quote! {
        #[allow(
            non_snake_case,
            unused_parens,
            clippy::all,
            clippy::pedantic,
            clippy::nursery,
            clippy::approx_constant,
            clippy::excessive_precision,
            clippy::unreadable_literal,
            clippy::many_single_char_names,
            clippy::too_many_lines,
            clippy::suboptimal_flops
        )]
    }
}

/// A signed `f64` literal expression (`f64::INFINITY` for open limits).
pub(crate) fn signed_float(value: f64) -> TokenStream {
    if value == f64::INFINITY {
        return quote! { f64::INFINITY };
    }
    if value == f64::NEG_INFINITY {
        return quote! { f64::NEG_INFINITY };
    }
    let lit = float_literal(value.abs());
    if value < 0.0 || (value == 0.0 && value.is_sign_negative()) {
        quote! { -#lit }
    } else {
        quote! { #lit }
    }
}

fn array_fn(name: &str, doc: &str, dof: &Literal, len: usize, body: &Body) -> TokenStream {
    let name = quote::format_ident!("{}", name);
    let len = Literal::usize_unsuffixed(len);
    let Body { stmts, outputs, .. } = body;
    quote! {
        #[doc = #doc]
        #[inline]
        #[must_use]
        pub fn #name(q: &[f64; #dof]) -> [f64; #len] {
            #stmts
            [#(#outputs),*]
        }
    }
}

/// Generates every item for `target` from `model`.
pub fn generate(model: &RobotModel, target: &Target) -> Generated {
    let compiled = compile(model);
    let CompiledRobot {
        dag,
        dof,
        fk,
        jacobian,
        det,
        forearm,
        wrist,
    } = &compiled;
    let names = AngleNames::new(dag, model);
    let dof_lit = Literal::usize_unsuffixed(*dof);
    let robot = &model.name;

    let fk_body = body(dag, &names, fk);
    let jac_body = body(dag, &names, jacobian);
    let det_body = det.map(|d| body(dag, &names, &[d]));
    let forearm_body = forearm.as_ref().map(|f| body(dag, &names, f));
    let wrist_body = wrist.as_ref().map(|w| body(dag, &names, w));

    let fk_fn = array_fn(
        "fk_array",
        &format!(
            " Pose `T_base_last` of `{robot}` (base and tool transforms included) as the \
             row-major 3×4 `[R | p]` (metres), for joint values `q` (radians / metres)."
        ),
        &dof_lit,
        12,
        &fk_body,
    );
    let jac_fn = array_fn(
        "jacobian_array",
        &format!(
            " Geometric Jacobian of `{robot}`, 6×{dof} column-major (entry `(row, col)` at \
             `col * 6 + row`), rows `(vx, vy, vz, wx, wy, wz)` of the last frame's origin in \
             the base frame."
        ),
        &dof_lit,
        6 * dof,
        &jac_body,
    );
    let det_fn = det_body.as_ref().map(|b| {
        let Body { stmts, outputs, .. } = b;
        let doc = format!(
            " Determinant of the 6×6 Jacobian of `{robot}` (rows `[v; ω]`), expanded \
             symbolically at compile time."
        );
        quote! {
            #[doc = #doc]
            #[inline]
            #[must_use]
            pub fn det_array(q: &[f64; #dof_lit]) -> f64 {
                #stmts
                #(#outputs)*
            }
        }
    });
    let forearm_fn = forearm_body.as_ref().map(|b| {
        array_fn(
            "forearm_array",
            &format!(
                " Forearm frame `T_base_F` of `{robot}` (base transform included), row-major \
                 3×4 `[R | p]`, per the file's `[ik]` section."
            ),
            &dof_lit,
            12,
            b,
        )
    });
    let wrist_fn = wrist_body.as_ref().map(|b| {
        array_fn(
            "wrist_array",
            &format!(
                " Wrist chain `T_F_last` of `{robot}` (tool transform included), row-major \
                 3×4 `[R | p]`, per the file's `[ik]` section."
            ),
            &dof_lit,
            12,
            b,
        )
    });

    let joint_names = model.joints.iter().map(|j| j.name.as_str());
    let joint_kinds = model.joints.iter().map(|j| match j.kind {
        JointKind::Revolute => quote! { ::kinematics::model::JointKind::Revolute },
        JointKind::Prismatic => quote! { ::kinematics::model::JointKind::Prismatic },
    });
    let joint_limits = model.joints.iter().map(|j| match j.limits {
        Some(l) => {
            let (min, max) = (signed_float(l.min), signed_float(l.max));
            quote! {
                ::core::option::Option::Some(::kinematics::model::Limits { min: #min, max: #max })
            }
        }
        None => quote! { ::core::option::Option::None },
    });

    let include = match &target.source {
        RobotSource::ManifestRelative(path) => {
            quote! { include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/", #path)) }
        }
        RobotSource::Absolute(path) => quote! { include_str!(#path) },
    };
    let file_name = target.source.path();
    let allow = allow_attribute();
    let ident = &target.ident;
    let (impl_generics, ty_generics, where_clause) = target.generics.split_for_impl();

    let doc_dof = format!(" Number of joints of `{robot}`.");
    let (doc_source, toml_source) = match &target.toml_text {
        None => (
            format!(" The robot file `{file_name}`, embedded at compile time."),
            include.clone(),
        ),
        Some(text) => (
            format!(
                " The TOML robot file `{file_name}` was imported as at compile time (the \
                 file itself is embedded by `include_str!` only so that editing it rebuilds)."
            ),
            quote! { #text },
        ),
    };

    let to_matrix = quote! {
        ::kinematics::nalgebra::Matrix4::new(
            m[0], m[1], m[2], m[3],
            m[4], m[5], m[6], m[7],
            m[8], m[9], m[10], m[11],
            0.0, 0.0, 0.0, 1.0,
        )
    };
    let len_msg = format!("joint vector of `{robot}` must have {dof} entries");
    let as_array = quote! {
        let q: &[f64; #dof_lit] = q.try_into().expect(#len_msg);
    };
    let det_impl = if det.is_some() {
        quote! { #as_array Self::det_array(q) }
    } else {
        quote! { let _ = q; f64::NAN }
    };
    let forearm_impl = if forearm.is_some() {
        quote! { #as_array let m = Self::forearm_array(q); ::core::option::Option::Some(#to_matrix) }
    } else {
        quote! { let _ = q; ::core::option::Option::None }
    };
    let wrist_impl = if wrist.is_some() {
        quote! { #as_array let m = Self::wrist_array(q); ::core::option::Option::Some(#to_matrix) }
    } else {
        quote! { let _ = q; ::core::option::Option::None }
    };
    let plan_method = crate::plan::plan_method(model);
    let general_method = crate::plan::general6r_method(model);
    let motion_fk = kinematics_schema::plan::GeometricPlan::for_model(model)
        .and_then(|plan| crate::plan::motion_map(dag, &plan))
        .map(|map| {
            let b = crate::emit::body_with(dag, &names, fk, crate::emit::TrigSource::Motions(&map));
            let Body { stmts, outputs, .. } = b;
            let doc = format!(
                " Pose `T_base_last` of `{robot}` like [`Self::fk_array`], from the cosine and \
                 sine of each motion variable (`cs[k] = [cos u_k, sin u_k]`, chain order, \
                 `u = C q`), without trigonometric calls: how the closed-form IK checks its \
                 answers."
            );
            quote! {
                #[doc = #doc]
                #[inline]
                #[must_use]
                pub fn fk_motion_trig_array(cs: &[[f64; 2]; 6]) -> [f64; 12] {
                    #stmts
                    [#(#outputs),*]
                }
            }
        });
    let ik_all_fn = crate::plan::ik_all_fn(model, motion_fk.is_some());
    let expect_msg =
        format!("robot file `{file_name}` was validated at compile time by #[derive(Robot)]");

    let tokens = quote! {
        const _: &str = #include;

        #allow
        impl #impl_generics #ident #ty_generics #where_clause {
            #[doc = #doc_dof]
            pub const DOF: usize = #dof_lit;
            /// Joint names, in joint-vector order.
            pub const JOINT_NAMES: [&'static str; #dof_lit] = [#(#joint_names),*];
            /// Joint kinds, in joint-vector order.
            pub const JOINT_KINDS: [::kinematics::model::JointKind; #dof_lit] = [#(#joint_kinds),*];
            /// Hard joint limits in SI units (radians / metres), `None` where the file declares none.
            pub const JOINT_LIMITS: [::core::option::Option<::kinematics::model::Limits>; #dof_lit] =
                [#(#joint_limits),*];
            #[doc = #doc_source]
            pub const TOML_SOURCE: &'static str = #toml_source;

            #fk_fn
            #jac_fn
            #det_fn
            #forearm_fn
            #wrist_fn
            #motion_fk
            #ik_all_fn
        }

        #allow
        impl #impl_generics ::kinematics::Kinematics for #ident #ty_generics #where_clause {
            fn model(&self) -> &::kinematics::model::RobotModel {
                static MODEL: ::std::sync::OnceLock<::kinematics::model::RobotModel> =
                    ::std::sync::OnceLock::new();
                MODEL.get_or_init(|| {
                    ::kinematics::schema::parse_str(Self::TOML_SOURCE, #file_name).expect(#expect_msg)
                })
            }

            fn fk_unchecked(&self, q: &[f64]) -> ::kinematics::nalgebra::Matrix4<f64> {
                #as_array
                let m = Self::fk_array(q);
                #to_matrix
            }

            fn jacobian_unchecked(&self, q: &[f64], out: &mut [f64]) {
                #as_array
                out.copy_from_slice(&Self::jacobian_array(q));
            }

            #[inline]
            fn det_unchecked(&self, q: &[f64]) -> f64 {
                #det_impl
            }

            fn forearm_unchecked(&self, q: &[f64]) -> ::core::option::Option<::kinematics::nalgebra::Matrix4<f64>> {
                #forearm_impl
            }

            fn wrist_unchecked(&self, q: &[f64]) -> ::core::option::Option<::kinematics::nalgebra::Matrix4<f64>> {
                #wrist_impl
            }

            fn dof(&self) -> usize {
                #dof_lit
            }

            fn ik_cache(&self) -> ::core::option::Option<&::kinematics::ik::prepared::IkCache> {
                // One per type: every value of the type has the model above.
                static CACHE: ::kinematics::ik::prepared::IkCache =
                    ::kinematics::ik::prepared::IkCache::new();
                ::core::option::Option::Some(&CACHE)
            }

            #plan_method
            #general_method
        }
    };
    Generated {
        tokens,
        stats: RobotStats {
            fk: fk_body.stats,
            jacobian: jac_body.stats,
            det: det_body.map(|b| b.stats),
            forearm: forearm_body.map(|b| b.stats),
            wrist: wrist_body.map(|b| b.stats),
        },
    }
}
