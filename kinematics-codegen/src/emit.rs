//! Turning DAG outputs into a Rust function body.
//!
//! The body is: one `sin_cos` ([`kinematics::trig::sin_cos`], inlinable; or a lone library
//! `sin`/`cos`) per angle the outputs need, then one
//! `let tN = ...;` per arithmetic node used more than once, then the output expressions.
//! Single-use nodes are inlined; negations are always inlined (they are free), so a node
//! reached twice only through negations is still bound once. Parentheses are emitted only
//! where precedence requires them, so evaluation order is exactly the DAG's.

use std::collections::HashSet;

use kinematics_schema::model::RobotModel;
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use crate::expr::{Dag, Node, NodeId};

/// Variable names of every angle's sine and cosine.
#[derive(Clone, Debug)]
pub struct AngleNames {
    sin: Vec<Ident>,
    cos: Vec<Ident>,
}

impl AngleNames {
    /// `s_<joint>`/`c_<joint>` for a single joint variable, `s_<j1>_<j2>` for a sum of joint
    /// variables, `s_angleK` otherwise; deduplicated.
    pub fn new(dag: &Dag, model: &RobotModel) -> Self {
        let mut taken = HashSet::new();
        let mut sin = Vec::new();
        let mut cos = Vec::new();
        for (k, angle) in dag.angles().iter().enumerate() {
            let stem = if angle.terms.iter().all(|&(_, c)| c == 1.0) {
                angle
                    .terms
                    .iter()
                    .map(|&(j, _)| model.joints[j].name.as_str())
                    .collect::<Vec<_>>()
                    .join("_")
            } else {
                format!("angle{k}")
            };
            let mut unique = stem.clone();
            let mut n = 1;
            while !taken.insert(unique.clone()) {
                unique = format!("{stem}_{n}");
                n += 1;
            }
            sin.push(format_ident!("s_{}", unique));
            cos.push(format_ident!("c_{}", unique));
        }
        AngleNames { sin, cos }
    }
}

/// Operation counts of one emitted function.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FnStats {
    /// `sin_cos` calls.
    pub sin_cos: usize,
    /// Lone `sin` or `cos` calls.
    pub lone_trig: usize,
    /// Additions and subtractions (including those inside composite angles).
    pub add: usize,
    /// Multiplications (including coefficients of composite angles).
    pub mul: usize,
    /// Negations.
    pub neg: usize,
    /// `let` bindings of shared sub-expressions.
    pub lets: usize,
}

/// An emitted function body.
#[derive(Clone, Debug)]
pub struct Body {
    /// Statements: trig calls and shared sub-expressions.
    pub stmts: TokenStream,
    /// One expression per requested output, in order.
    pub outputs: Vec<TokenStream>,
    /// Operation counts.
    pub stats: FnStats,
}

/// Operator precedence of an emitted expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    Sum,
    Product,
    Unary,
    Atom,
}

struct Emitter<'a> {
    dag: &'a Dag,
    names: &'a AngleNames,
    bound: Vec<Option<Ident>>,
    stats: FnStats,
}

/// Where a body reads each angle's sine and cosine from.
#[derive(Clone, Copy, Debug)]
pub enum TrigSource<'a> {
    /// `sin_cos` of the angle, computed from `q: &[f64; N]`.
    Joints,
    /// From `cs: &[[f64; 2]; M]` (cosine, sine of motion variables): angle `k` is
    /// `sign_k · u_{motion_k}`, given as `(motion_k, sign_k)`; no trigonometric call.
    Motions(&'a [(usize, f64)]),
}

/// Emits the body computing `outputs` from `q: &[f64; N]`.
pub fn body(dag: &Dag, names: &AngleNames, outputs: &[NodeId]) -> Body {
    body_with(dag, names, outputs, TrigSource::Joints)
}

/// Emits the body computing `outputs`, reading the angles' trigonometry from `source`.
pub fn body_with(
    dag: &Dag,
    names: &AngleNames,
    outputs: &[NodeId],
    source: TrigSource<'_>,
) -> Body {
    let reach = dag.reachable(outputs);
    // refs[n]: how many times n's expression would be written if nothing were bound except
    // the nodes decided so far (parents have larger ids, so they are decided first).
    let mut refs = vec![0usize; dag.len()];
    for o in outputs {
        refs[o.index()] += 1;
    }
    let mut binds = vec![false; dag.len()];
    for index in (0..dag.len()).rev() {
        if !reach[index] || refs[index] == 0 {
            continue;
        }
        let id = NodeId::from_index(index);
        match dag.node(id) {
            Node::Neg(child) => refs[child.index()] += refs[index],
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => {
                binds[index] = refs[index] >= 2;
                refs[a.index()] += 1;
                refs[b.index()] += 1;
            }
            Node::Const(_) | Node::Var(_) | Node::Sin(_) | Node::Cos(_) => {}
        }
    }

    let mut emitter = Emitter {
        dag,
        names,
        bound: vec![None; dag.len()],
        stats: FnStats::default(),
    };
    let mut stmts = TokenStream::new();
    // Trig calls, one per angle reached.
    let mut sin_used = vec![false; dag.angles().len()];
    let mut cos_used = vec![false; dag.angles().len()];
    let mut q_used = false;
    for (index, &r) in reach.iter().enumerate() {
        if !r {
            continue;
        }
        match dag.node(NodeId::from_index(index)) {
            Node::Sin(a) => sin_used[a.index()] = true,
            Node::Cos(a) => cos_used[a.index()] = true,
            Node::Var(_) => q_used = true,
            _ => {}
        }
    }
    for k in 0..dag.angles().len() {
        let (s, c) = (&names.sin[k], &names.cos[k]);
        if !(sin_used[k] || cos_used[k]) {
            continue;
        }
        if let TrigSource::Motions(map) = source {
            let (m, sign) = map[k];
            let m = Literal::usize_unsuffixed(m);
            let sin = if sign < 0.0 {
                quote! { -cs[#m][1] }
            } else {
                quote! { cs[#m][1] }
            };
            stmts.extend(match (sin_used[k], cos_used[k]) {
                (true, true) => quote! { let (#s, #c) = (#sin, cs[#m][0]); },
                (true, false) => quote! { let #s = #sin; },
                _ => quote! { let #c = cs[#m][0]; },
            });
            continue;
        }
        q_used = true;
        let mut arg = emitter.angle_expr(k);
        if dag.angles()[k].single_joint().is_none() {
            arg = quote! { (#arg) };
        }
        stmts.extend(match (sin_used[k], cos_used[k]) {
            (true, true) => {
                emitter.stats.sin_cos += 1;
                quote! { let (#s, #c) = ::kinematics::trig::sin_cos(#arg); }
            }
            (true, false) => {
                emitter.stats.lone_trig += 1;
                quote! { let #s = #arg.sin(); }
            }
            _ => {
                emitter.stats.lone_trig += 1;
                quote! { let #c = #arg.cos(); }
            }
        });
    }
    if !q_used && matches!(source, TrigSource::Joints) {
        stmts.extend(quote! { let _ = q; });
    }
    let bound_nodes = binds
        .iter()
        .enumerate()
        .filter(|(_, b)| **b)
        .map(|(i, _)| i);
    for (next, index) in bound_nodes.enumerate() {
        let (expr, _) = emitter.expr(NodeId::from_index(index));
        let name = format_ident!("t{}", next.to_string());
        emitter.stats.lets += 1;
        stmts.extend(quote! { let #name = #expr; });
        emitter.bound[index] = Some(name);
    }
    let outputs = outputs.iter().map(|&o| emitter.expr(o).0).collect();
    Body {
        stmts,
        outputs,
        stats: emitter.stats,
    }
}

/// An `f64` literal token (`value >= 0`).
pub fn float_literal(value: f64) -> Literal {
    let mut lit = Literal::f64_unsuffixed(value);
    lit.set_span(Span::call_site());
    lit
}

impl Emitter<'_> {
    fn angle_expr(&mut self, k: usize) -> TokenStream {
        let angle = &self.dag.angles()[k];
        let mut out = TokenStream::new();
        for (i, &(joint, coeff)) in angle.terms.iter().enumerate() {
            let index = Literal::usize_unsuffixed(joint);
            let magnitude = coeff.abs();
            let term = if magnitude == 1.0 {
                quote! { q[#index] }
            } else {
                self.stats.mul += 1;
                let lit = float_literal(magnitude);
                quote! { #lit * q[#index] }
            };
            if i == 0 {
                // Canonical angles have a positive first coefficient.
                out.extend(term);
            } else {
                self.stats.add += 1;
                if coeff < 0.0 {
                    out.extend(quote! { - #term });
                } else {
                    out.extend(quote! { + #term });
                }
            }
        }
        out
    }

    fn wrap(&mut self, id: NodeId, min: Prec) -> TokenStream {
        let (tokens, prec) = self.expr(id);
        if prec < min {
            quote! { (#tokens) }
        } else {
            tokens
        }
    }

    fn expr(&mut self, id: NodeId) -> (TokenStream, Prec) {
        if let Some(name) = &self.bound[id.index()] {
            return (quote! { #name }, Prec::Atom);
        }
        match self.dag.node(id) {
            Node::Const(bits) => {
                let value = f64::from_bits(bits);
                let lit = float_literal(value.abs());
                if value < 0.0 {
                    (quote! { -#lit }, Prec::Unary)
                } else {
                    (quote! { #lit }, Prec::Atom)
                }
            }
            Node::Var(j) => {
                let index = Literal::usize_unsuffixed(j);
                (quote! { q[#index] }, Prec::Atom)
            }
            Node::Sin(a) => {
                let name = &self.names.sin[a.index()];
                (quote! { #name }, Prec::Atom)
            }
            Node::Cos(a) => {
                let name = &self.names.cos[a.index()];
                (quote! { #name }, Prec::Atom)
            }
            Node::Add(a, b) => {
                self.stats.add += 1;
                let (l, r) = (self.wrap(a, Prec::Sum), self.wrap(b, Prec::Product));
                (quote! { #l + #r }, Prec::Sum)
            }
            Node::Sub(a, b) => {
                self.stats.add += 1;
                let (l, r) = (self.wrap(a, Prec::Sum), self.wrap(b, Prec::Product));
                (quote! { #l - #r }, Prec::Sum)
            }
            Node::Mul(a, b) => {
                self.stats.mul += 1;
                let (l, r) = (self.wrap(a, Prec::Product), self.wrap(b, Prec::Unary));
                (quote! { #l * #r }, Prec::Product)
            }
            Node::Neg(a) => {
                self.stats.neg += 1;
                match self.dag.node(a) {
                    // -(x * y) == (-x) * y exactly; write it without parentheses.
                    Node::Mul(x, y) if self.bound[a.index()].is_none() => {
                        self.stats.mul += 1;
                        let (l, r) = (self.wrap(x, Prec::Unary), self.wrap(y, Prec::Unary));
                        (quote! { -#l * #r }, Prec::Product)
                    }
                    _ => {
                        let inner = self.wrap(a, Prec::Unary);
                        (quote! { -#inner }, Prec::Unary)
                    }
                }
            }
        }
    }
}
