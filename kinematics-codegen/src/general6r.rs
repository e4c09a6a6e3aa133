//! The general 6R solver's elimination, done at compile time: for a six-revolute chain without
//! a closed form, the pose-independent preparation ([`Prepared6r`]: length scale, the six chain
//! variants and their left-side coefficient matrices, the joint coupling) is written out as a
//! `static`, and the right-side coefficients of each variant as straight-line code in the 12
//! pose entries with the robot's constants folded.
//!
//! The right side (module docs of `kinematics_schema::general6r`) is `Y = K F` with a
//! pose-independent `K` (14×9×15) and `F = [1, fourteen(p', z)]`, where
//! `p' = p − p01 − r (r_6tᵀ p6t)` and `z = r (r_6tᵀ h6)` are affine in the target `(r, p)`.
//! The generated function computes `p'`, `z` and their 14 functions (about 40 flops) and then
//! each of the 126 entries of `Y` as a linear combination of them, with the zero entries of
//! `K` (the robot's zero lengths, its axes along frame axes) dropped. The preparation is the
//! same code the interpreter runs at load time ([`Prepared6r::for_model`], [`Chain::right_map`]),
//! so the generated solver and the interpreter's agree to rounding.

use kinematics_schema::general6r::{Chain, Prepared6r, RightProgram, Variant};
use kinematics_schema::model::RobotModel;
use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};

use crate::emit::float_literal;
use crate::items::signed_float;

fn vec3(v: &[f64; 3]) -> TokenStream {
    let [a, b, c] = v.map(signed_float);
    quote! { [#a, #b, #c] }
}

fn mat3(m: &[[f64; 3]; 3]) -> TokenStream {
    let rows = m.iter().map(vec3);
    quote! { [#(#rows),*] }
}

fn chain_expr(c: &Chain) -> TokenStream {
    let h = c.h.iter().map(vec3);
    let p = c.p.iter().map(vec3);
    let r = mat3(&c.r_6t);
    quote! {
        ::kinematics::schema::general6r::Chain {
            h: [#(#h),*],
            p: [#(#p),*],
            r_6t: #r,
        }
    }
}

fn variant_expr(v: &Variant) -> TokenStream {
    let chain = chain_expr(&v.chain);
    let mats = v.left.p.iter().map(|m| {
        let rows = m.iter().map(|row| {
            let row = row.iter().map(|&x| signed_float(x));
            quote! { [#(#row),*] }
        });
        quote! { [#(#rows),*] }
    });
    let (reversed, perturbed) = (v.reversed, v.perturbed);
    quote! {
        ::kinematics::schema::general6r::Variant {
            chain: #chain,
            left: ::kinematics::schema::general6r::LeftSide { p: [#(#mats),*] },
            reversed: #reversed,
            perturbed: #perturbed,
        }
    }
}

/// A constant expression of type `::kinematics::schema::general6r::Prepared6r` holding `p`.
pub fn prepared_expr(p: &Prepared6r) -> TokenStream {
    let scale = signed_float(p.scale);
    let original = chain_expr(&p.original);
    let variants = p.variants.iter().map(variant_expr);
    let joints = match &p.joints_from_motion {
        Some(c) => {
            let rows = c.iter().map(|row| {
                let row = row.iter().map(|&x| signed_float(x));
                quote! { [#(#row),*] }
            });
            quote! { ::core::option::Option::Some([#(#rows),*]) }
        }
        None => quote! { ::core::option::Option::None },
    };
    quote! {
        ::kinematics::schema::general6r::Prepared6r {
            scale: #scale,
            original: #original,
            variants: [#(#variants),*],
            joints_from_motion: #joints,
        }
    }
}

/// A sum in the evaluation order of [`RightProgram`]: `start` (if any), then each
/// `(coefficient, operand)` left to right, the operand `None` standing for the constant 1;
/// `1 · x` is written `x`, a negative coefficient as a subtraction; `0.0` when empty.
fn ordered_sum(start: Option<TokenStream>, terms: &[(f64, Option<TokenStream>)]) -> TokenStream {
    let mut out = start.unwrap_or_default();
    for (c, x) in terms {
        let m = c.abs();
        let lit = float_literal(m);
        let e = match x {
            None => quote! { #lit },
            Some(x) if m == 1.0 => x.clone(),
            Some(x) => quote! { #lit * #x },
        };
        let first = out.is_empty();
        match (first, *c < 0.0) {
            (true, false) => out.extend(e),
            (true, true) => out.extend(quote! { -#e }),
            (false, false) => out.extend(quote! { + #e }),
            (false, true) => out.extend(quote! { - #e }),
        }
    }
    if out.is_empty() {
        quote! { 0.0 }
    } else {
        out
    }
}

/// How many terms the generated right side of `chain` sums (the entries of `K` that are not
/// zero).
pub fn right_side_terms(chain: &Chain) -> usize {
    RightProgram::new(chain).terms.len()
}

/// A function `fn name(r: &[[f64; 3]; 3], p: &[f64; 3]) -> [[f64; 9]; 14]` (a
/// `::kinematics::ik::general6r::RightSideFn`) computing the right-side coefficient matrix of
/// `chain` for the target `(r, p)` in the chain's orientation and scaled length unit: the
/// operations of [`RightProgram::eval`], in the same order, with its coefficients as literals.
pub fn right_side_fn(name: &Ident, chain: &Chain) -> TokenStream {
    let program = RightProgram::new(chain);
    let index = proc_macro2::Literal::usize_unsuffixed;
    let mut stmts = TokenStream::new();
    for i in 0..3 {
        let li = index(i);
        let terms: Vec<(f64, Option<TokenStream>)> = program.point[i]
            .iter()
            .map(|&(j, c)| {
                let lj = index(j);
                (c, (j < 3).then(|| quote! { r[#li][#lj] }))
            })
            .collect();
        let rhs = ordered_sum(Some(quote! { p[#li] }), &terms);
        let name = format_ident!("pr{}", i);
        stmts.extend(quote! { let #name = #rhs; });
    }
    for i in 0..3 {
        let li = index(i);
        let terms: Vec<(f64, Option<TokenStream>)> = program.axis[i]
            .iter()
            .map(|&(j, c)| {
                let lj = index(j);
                (c, Some(quote! { r[#li][#lj] }))
            })
            .collect();
        let rhs = ordered_sum(None, &terms);
        let name = format_ident!("z{}", i);
        stmts.extend(quote! { let #name = #rhs; });
    }
    // `fourteen(p', z)`, operation for operation.
    stmts.extend(quote! {
        let pp = pr0 * pr0 + pr1 * pr1 + pr2 * pr2;
        let pz = pr0 * z0 + pr1 * z1 + pr2 * z2;
        let c0 = pr1 * z2 - pr2 * z1;
        let c1 = pr2 * z0 - pr0 * z2;
        let c2 = pr0 * z1 - pr1 * z0;
        let l0 = pp * z0 - 2.0 * pz * pr0;
        let l1 = pp * z1 - 2.0 * pz * pr1;
        let l2 = pp * z2 - 2.0 * pz * pr2;
    });
    // F[1..15] in the order of `fourteen(p', z)`.
    let f: Vec<TokenStream> = [
        "pr0", "pr1", "pr2", "z0", "z1", "z2", "pp", "pz", "c0", "c1", "c2", "l0", "l1", "l2",
    ]
    .iter()
    .map(|n| {
        let id = Ident::new(n, Span::call_site());
        quote! { #id }
    })
    .collect();
    let entry = |n: usize| {
        let terms: Vec<(f64, Option<TokenStream>)> = program.terms
            [program.starts[n]..program.starts[n + 1]]
            .iter()
            .map(|&(j, c)| (c, (j > 0).then(|| f[j - 1].clone())))
            .collect();
        ordered_sum(None, &terms)
    };
    let rows = (0..14).map(|e| {
        let entries = (0..9).map(|col| entry(9 * e + col));
        quote! { [#(#entries),*] }
    });
    quote! {
        #[inline]
        fn #name(r: &[[f64; 3]; 3], p: &[f64; 3]) -> [[f64; 9]; 14] {
            #stmts
            [#(#rows),*]
        }
    }
}

/// The `Kinematics::general6r` method for a six-revolute chain without a closed form (the
/// selection of [`Prepared6r::for_model`]): the preparation in a `static`, the right side of
/// each variant as generated functions, and the solver assembled on first use by
/// `General6r::from_generated` (which computes only the pose-independent deflation subspaces
/// and the singular-variant check). Nothing for other robots (the trait's default answers
/// `None`).
pub fn general6r_method(model: &RobotModel) -> TokenStream {
    let Some(prepared) = Prepared6r::for_model(model) else {
        return TokenStream::new();
    };
    let expr = prepared_expr(&prepared);
    let names: Vec<Ident> = (0..6usize)
        .map(|k| format_ident!("right_side_{}", k))
        .collect();
    let fns = names
        .iter()
        .zip(&prepared.variants)
        .map(|(name, v)| right_side_fn(name, &v.chain));
    quote! {
        fn general6r(&self) -> ::core::option::Option<&::kinematics::ik::general6r::General6r> {
            // Computed at compile time by the derive: `Prepared6r::for_model` of this robot.
            static PREPARED: ::kinematics::schema::general6r::Prepared6r = #expr;
            #(#fns)*
            static SOLVER: ::std::sync::OnceLock<::kinematics::ik::general6r::General6r> =
                ::std::sync::OnceLock::new();
            ::core::option::Option::Some(SOLVER.get_or_init(|| {
                ::kinematics::ik::general6r::General6r::from_generated(
                    &PREPARED,
                    [#(#names),*],
                )
            }))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_drop_unit_factors_and_keep_their_order() {
        let x = || Some(quote! { x });
        let y = || Some(quote! { y });
        let s = |t: TokenStream| t.to_string();
        assert_eq!(s(ordered_sum(None, &[(1.0, x()), (-1.0, y())])), "x - y");
        assert_eq!(
            s(ordered_sum(None, &[(-2.5, None), (3.0, y())])),
            "- 2.5 + 3.0 * y"
        );
        assert_eq!(s(ordered_sum(None, &[])), "0.0");
        assert_eq!(
            s(ordered_sum(Some(quote! { p }), &[(-0.5, x())])),
            "p - 0.5 * x"
        );
    }
}
