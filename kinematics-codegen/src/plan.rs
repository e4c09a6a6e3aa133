//! The closed-form IK plan as generated code: the [`GeometricPlan`] the schema finds for the
//! robot, written out as a `static` so that no IK call classifies the chain again.

use kinematics_schema::classify::Family;
use kinematics_schema::model::RobotModel;
use kinematics_schema::plan::GeometricPlan;
use proc_macro2::TokenStream;
use quote::quote;

use crate::items::signed_float;

fn vec3(v: &[f64; 3]) -> TokenStream {
    let [a, b, c] = v.map(signed_float);
    quote! { [#a, #b, #c] }
}

fn family(f: Family) -> TokenStream {
    let path = quote! { ::kinematics::schema::classify::Family };
    let reversed = f.is_reversed();
    match f {
        Family::SphericalTwoParallel { .. } => {
            quote! { #path::SphericalTwoParallel { reversed: #reversed } }
        }
        Family::SphericalTwoIntersecting { .. } => {
            quote! { #path::SphericalTwoIntersecting { reversed: #reversed } }
        }
        Family::SphericalGeneral { .. } => {
            quote! { #path::SphericalGeneral { reversed: #reversed } }
        }
        Family::ThreeParallelTwoIntersecting { .. } => {
            quote! { #path::ThreeParallelTwoIntersecting { reversed: #reversed } }
        }
        Family::General => quote! { #path::General },
        Family::NotSixRevolute => quote! { #path::NotSixRevolute },
        Family::Coupled => quote! { #path::Coupled },
    }
}

/// A constant expression of type `::kinematics::schema::plan::GeometricPlan`.
pub fn plan_expr(plan: &GeometricPlan) -> TokenStream {
    let fam = family(plan.family);
    let h = plan.form.h.iter().map(vec3);
    let p = plan.form.p.iter().map(vec3);
    let r = plan.form.r_6t.iter().map(vec3);
    let c = plan.joints_from_motion.iter().map(|row| {
        let row = row.iter().map(|&x| signed_float(x));
        quote! { [#(#row),*] }
    });
    let cm = plan.motion_from_joints.iter().map(|row| {
        let row = row.iter().map(|&x| signed_float(x));
        quote! { [#(#row),*] }
    });
    let identity = plan.identity_coupling;
    quote! {
        ::kinematics::schema::plan::GeometricPlan {
            family: #fam,
            form: ::kinematics::schema::geometry::KinematicForm {
                h: [#(#h),*],
                p: [#(#p),*],
                r_6t: [#(#r),*],
            },
            joints_from_motion: [#(#c),*],
            motion_from_joints: [#(#cm),*],
            identity_coupling: #identity,
        }
    }
}

/// The `Kinematics::geometric_plan` method body for `model`: `Some(&PLAN)` with the plan in a
/// `static`, or `None`.
pub fn plan_method(model: &RobotModel) -> TokenStream {
    let body = match GeometricPlan::for_model(model) {
        Some(plan) => {
            let expr = plan_expr(&plan);
            quote! {
                static PLAN: ::kinematics::schema::plan::GeometricPlan = #expr;
                ::core::option::Option::Some(&PLAN)
            }
        }
        None => quote! { ::core::option::Option::None },
    };
    quote! {
        fn geometric_plan(&self) -> ::core::option::Option<&::kinematics::schema::plan::GeometricPlan> {
            #body
        }
    }
}

/// For each angle of the DAG, the motion variable it is (`angle = sign · u_motion`), matched
/// against the plan's coupling rows; `None` if some angle is not a single motion.
pub fn motion_map(dag: &crate::expr::Dag, plan: &GeometricPlan) -> Option<Vec<(usize, f64)>> {
    dag.angles()
        .iter()
        .map(|angle| {
            (0..6).find_map(|m| {
                let row = &plan.motion_from_joints[m];
                [1.0, -1.0].into_iter().find_map(|sign| {
                    let same = (0..6).all(|j| {
                        let c = angle
                            .terms
                            .iter()
                            .find(|&&(joint, _)| joint == j)
                            .map_or(0.0, |&(_, c)| c);
                        c == sign * row[j]
                    });
                    same.then_some((m, sign))
                })
            })
        })
        .collect()
}

/// The inherent `ik_all` of a robot with a closed-form plan (nothing otherwise): every real
/// solution, verified by the generated `fk_array`, polished with `jacobian_array` where the
/// table's structure holds only to within the classification's tolerance.
pub fn ik_all_fn(model: &RobotModel, has_motion_trig_fk: bool) -> TokenStream {
    let Some(plan) = GeometricPlan::for_model(model) else {
        return TokenStream::new();
    };
    let fk = if has_motion_trig_fk {
        quote! { |_q: &[f64; 6], cs: &[[f64; 2]; 6]| Self::fk_motion_trig_array(cs) }
    } else {
        quote! { |q: &[f64; 6], _cs: &[[f64; 2]; 6]| Self::fk_array(q) }
    };
    let expr = plan_expr(&plan);
    let solver = match plan.family {
        Family::SphericalTwoParallel { .. } => quote! { SphericalTwoParallel },
        Family::SphericalTwoIntersecting { .. } => quote! { SphericalTwoIntersecting },
        Family::SphericalGeneral { .. } => quote! { SphericalGeneral },
        Family::ThreeParallelTwoIntersecting { .. } => quote! { ThreeParallelTwoIntersecting },
        Family::General | Family::NotSixRevolute | Family::Coupled => return TokenStream::new(),
    };
    let doc = format!(
        " Every real inverse-kinematics solution of `{}` for `pose` (`T_base_last`, metres), \
         by the closed form `{}` found from the DH table at compile time: each joint vector \
         (radians, joint-vector order) verified once by the generated FK (from the solver's own cosines and sines where the table allows, else [`Self::fk_array`]) to 1e-10 m / 1e-10 rad; \
         no allocation and no classification of the chain per call (the family's solver is called directly, with the robot's constants folded). At a singular pose the set holds \
         representatives of each continuum ([`::kinematics::ik::geometric_plan::JointSolutions::continuum`]).\n\n \
         Errors: a pose that is not a finite homogeneous transform with a proper rotation (checked once, [`::kinematics::ik::ValidPose`]).",
        model.name,
        plan.family.solver_name()
    );
    quote! {
        #[doc = #doc]
        #[inline]
        pub fn ik_all(
            pose: &::kinematics::nalgebra::Matrix4<f64>,
        ) -> ::core::result::Result<
            ::kinematics::ik::geometric_plan::JointSolutions,
            ::kinematics::ik::IkError,
        > {
            // A `const`: the solver inlines with every entry of the form as a literal.
            const PLAN: ::kinematics::schema::plan::GeometricPlan = #expr;
            let pose = ::kinematics::ik::ValidPose::new(pose)?;
            ::kinematics::ik::geometric_plan::solve_joints_for::<::kinematics::ik::geometric::#solver>(
                &PLAN,
                &pose,
                #fk,
                Self::jacobian_array,
            )
        }
    }
}

/// The `Kinematics::general6r` method for a six-revolute chain without a closed form: the
/// elimination prepared at compile time ([`crate::general6r::general6r_method`]). Nothing for
/// other robots (the trait's default answers `None`).
pub fn general6r_method(model: &RobotModel) -> TokenStream {
    crate::general6r::general6r_method(model)
}
