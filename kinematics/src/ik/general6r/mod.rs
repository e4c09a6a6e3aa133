//! Every real inverse-kinematics solution of a general 6R chain, prepared once (at compile
//! time by `#[derive(Robot)]`, at load time by the interpreter) and solved per pose by one
//! eigenvalue problem, with a statement of completeness.
//!
//! # Method
//!
//! Raghavan & Roth's 14 loop-closure equations, reduced as in Manocha & Canny (1994) to a
//! 12×12 matrix polynomial `M(t) = A t² + B t + C` in the half-angle tangent of one joint
//! (see [`elimination`] for the derivation in product-of-exponentials form). This method
//! was chosen because its equations are bilinear in each joint's `(cos, sin)`, so every
//! coefficient is obtained *exactly* (to rounding) from a few evaluations of the chain's
//! kinematics on a `{0, π/2, π}` grid: no symbolic algebra, and the same code serves any
//! 6R chain. Everything that does not depend on the pose is prepared once by
//! [`kinematics_schema::general6r`] (the same code at compile time and at load time): the six
//! chain variants (below), their left-side matrices (joints 3, 4, 5) and the right side
//! (joints 1, 2) as a linear map `K` of the pose's own 14 functions. Per pose: the right-side
//! coefficients `Y = K F` (generated straight-line code for a derived robot,
//! [`General6r::from_generated`]; the same operations run from data by the interpreter,
//! [`General6r::from_prepared`]: both give the same bits), a 14×8 column-pivoted QR (the
//! elimination of the right-hand monomials), one 12×12 LU, the eigenvalues of a 24×24 matrix
//! (Hessenberg reduction and Francis QR, hand-written on fixed arrays: [`eigen`]) and, per
//! real root, a 12×12 column-pivoted QR (the null vector) and a Newton polish. Still done at
//! first use, also for a derived robot: the deflation subspaces (`eigen::Deflation`) and the
//! check of which exact variants have an identically singular pencil.
//!
//! Per pose:
//! 1. the roots `t` of `det M(t)` are the eigenvalues of the 24×24 companion matrix
//!    ([`eigen`]); the elimination angle is `u_e = φ + 2 atan t` with a fixed offset `φ`
//!    (the first of a fixed list that makes `A` well conditioned, per pose) so that no
//!    solution sits at `t = ∞` (a random linear-fractional change of variable);
//! 2. for each real (or nearly real) root, the null vector of `M(t)` gives `tan(u4/2)`,
//!    `tan(u5/2)` (as ratios of its monomial entries), the linear right-hand system gives
//!    `(cos, sin)` of `u1, u2`, and `u6` follows from the orientation;
//! 3. each candidate is polished by Newton's method on the full forward kinematics and kept
//!    only if it reproduces the pose to [`VERIFY_TOLERANCE`].
//!
//! The elimination joint is joint 3 of the chain as given, or joint 4 (joint 3 of the
//! reversed chain read from the tip, target `T⁻¹`: re-rooting the chain at its tip). Spurious
//! roots: 8 of the 24 roots are the images of `tan(u3/2) = ±i` (the factor `(1 + x3²)⁴` of
//! the determinant), complex and discarded. When the null space of `M(t)` at a root is
//! two-dimensional (two solutions share the elimination angle), both monomial vectors are
//! recovered from the shift structure of the null space (a 2×2 eigenproblem).
//!
//! # Special geometry
//!
//! Intersecting, parallel or perpendicular axes (every industrial arm, the FANUC CRX with
//! axes 2 ∥ 3 and 4 ∩ 5 ∩ … offsets) make the pencil *singular* (`det M(t) ≡ 0`), for
//! either elimination joint: no change of variable helps. Then the solver uses a seeded
//! perturbation of the chain ([`PERTURBATIONS`]: every axis turned, every inner offset moved
//! by about `1e-4`, then `1e-3`, of the length scale), which is generic; every candidate root of the
//! perturbed chain (real, or complex with `|Im t|` up to [`PERTURBED_NEAR_REAL`], since a
//! root that is multiple in the exact eliminant splits into a complex pair) is polished by
//! Newton on the **exact** chain and verified there. By the implicit function theorem every
//! non-singular solution of the exact chain has exactly one perturbed counterpart nearby,
//! from which Newton converges back to it; the perturbed variants are therefore run for the
//! forward and the reversed chain with different seeds, and the answer is certified only
//! when both pass their own checks and return the same set.
//!
//! Variants are tried in the order forward, reversed (each skipped when [`General6r::new`]
//! found its pencil identically singular), then the perturbed pairs (same seeded directions,
//! growing size); the first certified answer is returned, otherwise the union of all the
//! verified solutions found, with every reason. Certification of a special robot's pose
//! depends on the perturbation (size and direction): measured, not guaranteed.
//!
//! # Guarantee and its limits
//!
//! An answer with `certified == true` contains every real solution, up to the tolerances
//! below: the pencil was regular and well conditioned, every eigenvalue was classified as
//! clearly real or clearly complex, every real root gave a verified solution, no two real
//! roots gave the same solution, and no root's matrix had a third near-null direction. Each
//! check that fails is reported in [`General6rAnswer::reasons`]; the solutions found are
//! still returned (all verified). The classification uses floating-point eigenvalues with
//! thresholds, not interval bounds: it is a strong numerical certificate, not a proof. For
//! a perturbed answer (`perturbed == true`) the certificate is weaker still: it rests on the
//! perturbation being small against the conditioning of the solutions and on the agreement
//! of two independent perturbations. Singular poses with a continuum of solutions give a
//! singular pencil and are reported as not certified.
//!
//! Spurious roots are removed before the eigenvalue iteration: the 8 roots `t = ±i` span
//! a pose-independent invariant subspace of the companion matrix (`eigen::Deflation`), so
//! each pose solves a 16×16 eigenproblem (the subspace's invariance is checked per pose;
//! otherwise the full 24×24 problem is solved).
//!
//! Cost, measured on this shared 2-core machine (release, criterion
//! `kinematics/benches/general6r.rs`, group `general6r-per-pose`, 2026-12-15, other jobs
//! running: load average about 6): a random generic chain, median 35.6 µs per pose, p90
//! 45 µs, p99 184 µs (the percentile includes scheduler preemptions; without them the slowest
//! poses take about 60 µs). The target (30 µs median) is not reached. Where the time
//! goes (callgrind, generic chain): the Francis QR iteration about 40 %, the null vectors of
//! `M(t)` at the real roots (12×12 column-pivoted QR each) 20 %, the Newton polish 8 %, the
//! Hessenberg reduction 5 %. The FANUC CRX-10iA (special geometry: the two perturbed
//! variants, more candidate roots) costs about 5 times a generic chain.
//!
//! Generated against interpreted, one criterion run (group `general6r-generated`, 64 poses,
//! load average about 6): generic arm `tests/data/general6r-random.toml` median 32.5 µs
//! against 33.0 µs per pose; the right-side step alone 0.11 µs (generated) against 0.31 µs
//! (interpreted program) and 0.17 µs (the 9-point grid evaluation it replaces).

// Index loops over small matrices read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod eigen;
pub mod elimination;

use elimination::{
    Chain, LeftSide, M3, RightProgram, V3, cross, dot, expand12, mm, monomials, mtm, mv, rot, sub,
    to_half_angle,
};
use kinematics_schema::general6r::{Prepared6r, Variant};
use kinematics_schema::model::RobotModel;
use nalgebra::{Matrix4, Matrix6, Vector6};
use std::f64::consts::PI;
use std::fmt;

use crate::ik::geometric::KinematicForm;

/// A polished candidate is a solution when its forward kinematics reproduces the target to
/// this (metres for the position, and as a bound on every rotation-matrix entry).
pub const VERIFY_TOLERANCE: f64 = 1e-10;

/// An eigenvalue with `|Im t| ≤ REAL_TOLERANCE (1 + |t|)` is treated as real.
pub const REAL_TOLERANCE: f64 = 1e-7;

/// Eigenvalues with `REAL_TOLERANCE (1 + |t|) < |Im t| ≤ NEAR_REAL_TOLERANCE (1 + |t|)` are
/// tried too (a near-double real root can appear as a complex pair); one that gives no new
/// solution makes the answer uncertified, since its nature was not decided. Two real roots
/// `δ` apart come out of the eigensolver as a complex pair only when `δ` is of the order of
/// the square root of the eigenvalue error (about `1e-8` for a well-conditioned pencil), so a
/// pair with a larger imaginary part is taken to be complex.
pub const NEAR_REAL_TOLERANCE: f64 = 1e-5;

/// On a perturbed chain every root with `|Im t| ≤ PERTURBED_NEAR_REAL (1 + |t|)` is tried:
/// a real solution of the exact chain whose root is multiple in the exact eliminant (special
/// geometry) splits into a complex pair of size about `ε^(1/m)` for a perturbation `ε`.
pub const PERTURBED_NEAR_REAL: f64 = 0.1;

/// Why a [`General6r`] could not be prepared (shared with the derive macro's preparation).
pub use kinematics_schema::general6r::General6rError;

/// Why an answer is not certified complete.
#[derive(Clone, Debug, PartialEq)]
pub enum Uncertainty {
    /// The target pose has a non-finite entry (no solutions are returned).
    NonFiniteTarget,
    /// The leading matrix `A` was numerically singular for every offset tried (reciprocal
    /// condition given): the pencil is singular or nearly so (special geometry or a pose with
    /// a continuum of solutions).
    SingularPencil {
        /// Reciprocal 1-norm condition of the best `A`.
        rcond: f64,
    },
    /// The QR iteration for the eigenvalues did not converge.
    EigenFailure,
    /// A real root did not polish to a verified solution (its `t`).
    CandidateFailed {
        /// The root.
        t: f64,
    },
    /// A nearly real root (imaginary part given) was neither confirmed nor excluded.
    UndecidedRoot {
        /// Real part.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// Two real roots polished to the same solution: a double root, or a lost solution.
    MergedRoots,
    /// The two perturbed variants (forward and reversed chain, different perturbations)
    /// returned different solution sets (their sizes given).
    PerturbationsDisagree {
        /// Solutions from the perturbed forward chain.
        first: usize,
        /// Solutions from the perturbed reversed chain.
        second: usize,
    },
    /// At a real root the 12×12 matrix had a second near-null direction (ratio given):
    /// several solutions may share the elimination angle.
    SharedEliminationAngle {
        /// Second-smallest over largest singular value.
        ratio: f64,
    },
    /// This many of the (uncertified) answer's solutions are singular configurations (the
    /// Jacobian's smallest singular value at most [`SINGULAR_SOLUTION`] of its largest, in
    /// the length-scaled chain): multiple roots, which split differently under the
    /// perturbations, so that their count is not certified.
    SingularSolutions {
        /// Solutions at a singular configuration.
        count: usize,
    },
}

/// Relative smallest singular value of the Jacobian at which a solution counts as a singular
/// configuration ([`Uncertainty::SingularSolutions`]).
pub const SINGULAR_SOLUTION: f64 = 1e-8;

impl fmt::Display for Uncertainty {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Uncertainty::NonFiniteTarget => write!(f, "the target pose has a non-finite entry"),
            Uncertainty::SingularPencil { rcond } => write!(
                f,
                "singular pencil (reciprocal condition {rcond:.1e}): special geometry or a continuum of solutions"
            ),
            Uncertainty::EigenFailure => write!(f, "the eigenvalue iteration did not converge"),
            Uncertainty::CandidateFailed { t } => {
                write!(f, "the real root t = {t} gave no verified solution")
            }
            Uncertainty::UndecidedRoot { re, im } => write!(
                f,
                "the nearly real root {re} {im:+.1e}i was neither confirmed nor excluded"
            ),
            Uncertainty::MergedRoots => write!(f, "two real roots gave the same solution"),
            Uncertainty::PerturbationsDisagree { first, second } => write!(
                f,
                "the two perturbed chains disagree ({first} and {second} solutions)"
            ),
            Uncertainty::SingularSolutions { count } => write!(
                f,
                "{count} solution(s) at a singular configuration (det J = 0: solutions merging, \
                 which the perturbed chains split differently)"
            ),
            Uncertainty::SharedEliminationAngle { ratio } => write!(
                f,
                "several solutions may share the elimination angle (singular value ratio {ratio:.1e})"
            ),
        }
    }
}

pub use crate::ik::types::Completeness;

impl General6rAnswer {
    /// The completeness statement of this answer.
    pub fn completeness(&self) -> Completeness {
        let mut reasons: Vec<String> = Vec::new();
        for r in &self.reasons {
            let text = r.to_string();
            if !reasons.contains(&text) {
                reasons.push(text);
            }
        }
        Completeness {
            certified: self.certified,
            reasons,
        }
    }
}

/// The answer of [`General6r::solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct General6rAnswer {
    /// Verified solutions, motion variables `u1..u6` (radians, wrapped to `(−π, π]`), one
    /// per distinct solution modulo 2π.
    pub solutions: Vec<[f64; 6]>,
    /// Whether the set is certified to contain every real solution (module docs).
    pub certified: bool,
    /// Why not, when `certified` is false (empty otherwise).
    pub reasons: Vec<Uncertainty>,
    /// Whether the reversed chain (elimination joint 4) produced this answer.
    pub reversed: bool,
    /// Whether a perturbed copy of the chain produced the candidates (module docs,
    /// "Special geometry"); the solutions are still those of the exact chain.
    pub perturbed: bool,
}

/// One variant of the chain, prepared: forward or reversed, exact or perturbed.
#[derive(Clone, Debug)]
struct Prepared {
    chain: Chain,
    left: LeftSide,
    reversed: bool,
    perturbed: bool,
    /// The pencil was singular at every sample pose of [`General6r::new`] (special
    /// geometry: `det M(t) ≡ 0`, a polynomial identity in the pose): not tried.
    singular: bool,
    /// The pose-independent deflation of the spurious roots `t = ±i` (`eigen::Deflation`).
    deflation: Option<eigen::Deflation>,
    /// Position in [`General6r`]'s variants (selects the right-side function).
    index: usize,
}

impl Prepared {
    fn new(variant: &Variant, index: usize) -> Prepared {
        let left = variant.left;
        let deflation = eigen::Deflation::new(&left.p[1], &left.p[2], elimination::to_half_angle);
        Prepared {
            left,
            chain: variant.chain,
            reversed: variant.reversed,
            perturbed: variant.perturbed,
            singular: false,
            deflation,
            index,
        }
    }
}

/// The right-side coefficient matrix `Y` (14×9, over `(1, cos u1, sin u1) ⊗ (1, cos u2, sin
/// u2)`) of one variant's chain for a target `(R_0T, p_0T)` given in that variant's
/// orientation and scaled length unit: the function `#[derive(Robot)]` generates per variant
/// (straight-line code, the robot's constants folded), see [`General6r::from_generated`].
pub type RightSideFn = fn(&[[f64; 3]; 3], &[f64; 3]) -> [[f64; 9]; 14];

/// Where the per-pose right-side coefficients come from.
#[derive(Clone, Debug)]
enum RightSource {
    /// The interpreter: the program of each variant (the map `K` with its zero entries left
    /// out), prepared at load time and run from data; the same operations, in the same order,
    /// as the generated functions.
    Interpreted(Vec<RightProgram>),
    /// Generated code, one function per variant.
    Generated([RightSideFn; 6]),
}

/// A general 6R inverse-kinematics solver for one chain, prepared once (see the module docs).
///
/// Works in the motion variables `u` of a [`KinematicForm`]: `R_0T = rot(h1, u1) … rot(h6,
/// u6) r_6t`, `p_0T = p01 + R01 p12 + … + R06 p6t`, base frame, metres and radians. A robot
/// with coupled joints maps `u` to joints by its coupling inverse.
#[derive(Clone, Debug)]
pub struct General6r {
    /// Forward, reversed, then (forward perturbed, reversed perturbed) for each of
    /// [`PERTURBATIONS`]: tried in this order.
    variants: [Prepared; 6],
    /// Length scale (metres) dividing every offset, so the equations are of order one.
    scale: f64,
    /// Original (unscaled) chain, for verification.
    original: Chain,
    /// `C⁻¹` (row-major): joints `q = C⁻¹ u`, when prepared from a robot model.
    joints_from_motion: Option<[[f64; 6]; 6]>,
    /// The per-pose right-side coefficients.
    right: RightSource,
}

pub use kinematics_schema::general6r::PERTURBATIONS;

/// The reciprocal condition of the leading matrix `A` below which an answer is not certified
/// ([`Uncertainty::SingularPencil`]): the eigenvalue error grows like `ε / rcond`.
pub const CERTIFY_RCOND: f64 = 1e-9;

/// Seeded offsets tried for the elimination angle (radians): fixed irrational-looking values
/// so that results are reproducible.
const OFFSETS: [f64; 4] = [0.7390851332, 2.2360679775, -1.3862943611, 2.9512458];

impl General6r {
    /// Prepares the solver for a kinematic form (axes must be unit vectors, entries finite).
    pub fn new(form: &KinematicForm) -> Result<General6r, General6rError> {
        Ok(General6r::from_prepared(&Prepared6r::new(form)?))
    }

    /// The interpreter's solver for a preparation ([`Prepared6r::new`], `from_model` or
    /// `for_model`, done at load time): the right-side program of each variant
    /// ([`RightProgram`], the map `K`) is prepared here and run per pose from data.
    pub fn from_prepared(prepared: &Prepared6r) -> General6r {
        let maps = prepared
            .variants
            .iter()
            .map(|v| RightProgram::new(&v.chain))
            .collect();
        General6r::assemble(prepared, RightSource::Interpreted(maps))
    }

    /// The solver of a robot whose preparation and right-side coefficients were generated at
    /// compile time by `#[derive(Robot)]`: `prepared` is the generated `static` (the same
    /// data [`Prepared6r::for_model`] computes at load time) and `right[k]` the generated
    /// right side of variant `k` ([`RightSideFn`]). What remains to do at first use is
    /// pose-independent too: the deflation subspace of each variant and the check, on three
    /// sample poses, of which exact variants have an identically singular pencil.
    pub fn from_generated(prepared: &Prepared6r, right: [RightSideFn; 6]) -> General6r {
        General6r::assemble(prepared, RightSource::Generated(right))
    }

    fn assemble(prepared: &Prepared6r, right: RightSource) -> General6r {
        let variants = std::array::from_fn(|k| Prepared::new(&prepared.variants[k], k));
        let mut solver = General6r {
            variants,
            scale: prepared.scale,
            original: prepared.original,
            joints_from_motion: prepared.joints_from_motion,
            right,
        };
        // Sample poses (seeded joint vectors) decide once whether an exact variant's pencil is
        // identically singular.
        const SAMPLES: [[f64; 6]; 3] = [
            [0.31, -1.27, 2.03, 0.77, -2.41, 1.13],
            [-2.2, 0.45, -0.61, 2.87, 1.36, -0.29],
            [1.71, 2.6, 1.09, -1.53, 0.18, -2.94],
        ];
        for k in 0..2 {
            let prep = &solver.variants[k];
            let singular = SAMPLES.iter().all(|u| {
                let (r, p) = prep.chain.fk(u);
                solver
                    .solve_with(prep, &r, &p)
                    .reasons
                    .iter()
                    .any(|r| matches!(r, Uncertainty::SingularPencil { .. }))
            });
            solver.variants[k].singular = singular;
        }
        solver
    }

    /// Prepares the solver for a validated robot model of six revolute joints whose motion
    /// variables are an invertible linear map of the joints (`u = C q`, e.g. FANUC's
    /// `J2 + J3`); [`General6r::joint_variables`] maps answers back to joints.
    pub fn from_model(model: &RobotModel) -> Result<General6r, General6rError> {
        Ok(General6r::from_prepared(&Prepared6r::from_model(model)?))
    }

    /// The solver the IK driver uses for `model`: `Some` only for a six-revolute simple chain
    /// with no closed form ([`crate::schema::classify::Family::General`]) whose joint coupling
    /// is an integer matrix with an integer inverse (angles are solved modulo 2π). The
    /// interpreter's path ([`General6r::from_prepared`] of [`Prepared6r::for_model`]).
    pub fn for_model(model: &RobotModel) -> Option<General6r> {
        Prepared6r::for_model(model).map(|p| General6r::from_prepared(&p))
    }

    /// Whether the right-side coefficients come from generated code
    /// ([`General6r::from_generated`]) rather than the interpreter's load-time map.
    pub fn is_generated(&self) -> bool {
        matches!(self.right, RightSource::Generated(_))
    }

    /// The left-side coefficient matrices `P0, Pc, Ps` (14×9 each) of variant `k` (0–5, in
    /// the order of [`Prepared6r::variants`]); `None` for `k > 5`.
    pub fn left_side(&self, k: usize) -> Option<&[[[f64; 9]; 14]; 3]> {
        self.variants.get(k).map(|v| &v.left.p)
    }

    /// The right-side coefficient matrix `Y` (14×9) that variant `k` (0–5) uses for the target
    /// `(R_0T, p_0T)` (base frame, metres): from the generated code or the interpreter's map,
    /// whichever this solver holds. `None` for `k > 5`.
    pub fn right_side(&self, k: usize, r_0t: &M3, p_0t: &V3) -> Option<[[f64; 9]; 14]> {
        let prep = self.variants.get(k)?;
        let ps = p_0t.map(|v| v / self.scale);
        Some(if prep.reversed {
            let rt = elimination::transpose(r_0t);
            let pinv = mv(&rt, &ps).map(|v| -v);
            self.right_coefficients(prep, &rt, &pinv)
        } else {
            self.right_coefficients(prep, r_0t, &ps)
        })
    }

    /// `Y` of one variant for a target in its orientation and scale.
    #[inline]
    fn right_coefficients(&self, prep: &Prepared, r: &M3, p: &V3) -> [[f64; 9]; 14] {
        match &self.right {
            RightSource::Interpreted(programs) => programs[prep.index].eval(r, p),
            RightSource::Generated(f) => f[prep.index](r, p),
        }
    }

    /// Joint variables `q = C⁻¹ u` of motion variables `u` (radians; the identity unless
    /// prepared by [`General6r::from_model`] for a coupled robot). Not wrapped.
    pub fn joint_variables(&self, u: &[f64; 6]) -> [f64; 6] {
        match &self.joints_from_motion {
            None => *u,
            Some(c) => std::array::from_fn(|i| (0..6).map(|j| c[i][j] * u[j]).sum()),
        }
    }

    /// [`General6r::solve`] for a homogeneous pose `T_0T` (metres).
    pub fn solve_pose(&self, pose: &Matrix4<f64>) -> General6rAnswer {
        let r = std::array::from_fn(|i| std::array::from_fn(|j| pose[(i, j)]));
        let p = std::array::from_fn(|i| pose[(i, 3)]);
        self.solve(&r, &p)
    }

    /// Forward kinematics of the prepared form at motion variables `u` (radians): `(R_0T,
    /// p_0T)`, metres.
    pub fn fk(&self, u: &[f64; 6]) -> ([[f64; 3]; 3], [f64; 3]) {
        self.original.fk(u)
    }

    /// Every real solution `u` of `fk(u) = (r_0t, p_0t)` (rotation row-major, position in
    /// metres), with the completeness statement of the module docs.
    pub fn solve(&self, r_0t: &[[f64; 3]; 3], p_0t: &[f64; 3]) -> General6rAnswer {
        let finite = r_0t.iter().flatten().chain(p_0t).all(|v| v.is_finite());
        if !finite {
            return General6rAnswer {
                solutions: Vec::new(),
                certified: false,
                reasons: vec![Uncertainty::NonFiniteTarget],
                reversed: false,
                perturbed: false,
            };
        }
        let ps = p_0t.map(|v| v / self.scale);
        // Reversed chain: target T⁻¹ = (Rᵀ, −Rᵀ p).
        let rt = elimination::transpose(r_0t);
        let pinv = mv(&rt, &ps).map(|v| -v);
        let target = |prep: &Prepared| {
            if prep.reversed {
                self.solve_with(prep, &rt, &pinv)
            } else {
                self.solve_with(prep, r_0t, &ps)
            }
        };
        let mut all: Option<General6rAnswer> = None;
        let merge = |ans: General6rAnswer, all: &mut Option<General6rAnswer>| match all {
            None => *all = Some(ans),
            Some(acc) => {
                for s in ans.solutions {
                    push_distinct(&mut acc.solutions, s);
                }
                acc.reasons.extend(ans.reasons);
            }
        };
        for prep in self.variants[..2].iter().filter(|p| !p.singular) {
            let ans = target(prep);
            if ans.certified {
                return ans;
            }
            merge(ans, &mut all);
        }
        // Perturbed pairs, smaller perturbation first: certified only when both variants of
        // a pair pass their checks and agree.
        for pair in self.variants[2..].chunks(2) {
            let a = target(&pair[0]);
            let b = target(&pair[1]);
            let agree = a.solutions.len() == b.solutions.len()
                && a.solutions
                    .iter()
                    .all(|s| b.solutions.iter().any(|t| distance(s, t) <= 1e-7));
            if a.certified && b.certified && agree {
                return a;
            }
            let (na, nb) = (a.solutions.len(), b.solutions.len());
            merge(a, &mut all);
            merge(b, &mut all);
            if !agree && let Some(acc) = &mut all {
                acc.reasons.push(Uncertainty::PerturbationsDisagree {
                    first: na,
                    second: nb,
                });
            }
        }
        let mut all = all.expect("the perturbed variants were solved");
        all.certified = false;
        // Say so where solutions merge: at a singular configuration a multiple root splits
        // differently under each perturbation, which is why the variants disagree there.
        let mut singular: Vec<&[f64; 6]> = Vec::new();
        for u in &all.solutions {
            let (_, _, j) = fk_jacobian(&self.original, u);
            let sv = j.singular_values();
            // Counted once per solution of the driver (distinct beyond 1e-6).
            if sv.min() <= SINGULAR_SOLUTION * sv.max()
                && singular.iter().all(|s| distance(s, u) > 1e-6)
            {
                singular.push(u);
            }
        }
        let singular = singular.len();
        if singular > 0 {
            all.reasons
                .push(Uncertainty::SingularSolutions { count: singular });
        }
        all
    }

    /// One orientation. `r, p` are the (scaled) target of that orientation's chain;
    /// solutions are returned in the original chain's variables.
    fn solve_with(&self, prep: &Prepared, r: &M3, p: &V3) -> General6rAnswer {
        let chain = &prep.chain;
        let reversed = prep.reversed;
        let mut reasons = Vec::new();
        let rd = kinematics_schema::general6r::mmt(r, &chain.r_6t);
        let y = self.right_coefficients(prep, r, p);
        let elim = right_elimination(&y);
        let n = &elim.rows;
        let s = project(n, &prep.left, &y);
        // Offset φ: pick the best-conditioned leading matrix.
        let mut best: Option<(f64, Pencil, Option<eigen::Lu<12>>, f64)> = None;
        for &phi in &OFFSETS {
            let (sp, cp) = phi.sin_cos();
            let mats = pencil(&s, cp, sp);
            let (lu, rc) = match eigen::factor_with_rcond(&mats.0) {
                Some((lu, rc)) => (Some(lu), rc),
                None => (None, 0.0),
            };
            let good = rc > 1e-6;
            if best.as_ref().is_none_or(|b| rc > b.3) {
                best = Some((phi, mats, lu, rc));
            }
            if good {
                break;
            }
        }
        let (phi, (a, b, c), lu, rc) = best.expect("OFFSETS is not empty");
        let roots = lu.and_then(|lu| {
            eigen::quadratic_eigenvalues(&lu, rc, &b, &c, 1e-13, prep.deflation.as_ref())
        });
        let Some(roots) = roots else {
            reasons.push(if rc < 1e-13 {
                Uncertainty::SingularPencil { rcond: rc }
            } else {
                Uncertainty::EigenFailure
            });
            return General6rAnswer {
                solutions: Vec::new(),
                certified: false,
                reasons,
                reversed,
                perturbed: prep.perturbed,
            };
        };
        // A nearly singular leading matrix makes the eigenvalues unreliable (two real roots
        // can come out as a complex pair beyond the near-real band): the solutions found are
        // kept, but the answer is not certified (measured on a PUMA with every axis 1e-4 rad
        // off: rcond 2e-12, one of 7 solutions missed).
        if rc < CERTIFY_RCOND {
            reasons.push(Uncertainty::SingularPencil { rcond: rc });
        }
        let mut solutions: Vec<[f64; 6]> = Vec::new();
        let mut real_roots = 0usize;
        for &(re, im) in &roots {
            let size = 1.0 + (re * re + im * im).sqrt();
            let real = im.abs() <= REAL_TOLERANCE * size;
            let near = if prep.perturbed {
                PERTURBED_NEAR_REAL
            } else {
                NEAR_REAL_TOLERANCE
            };
            if !real && im.abs() > near * size {
                continue;
            }
            let u3 = phi + 2.0 * re.atan();
            let m = add_pencil(&a, &b, &c, re);
            let null = eigen::null_space(&m);
            let before = solutions.len();
            let mut polished = None;
            for w in candidate_vectors(&null) {
                let guess = back_substitute(chain, &prep.left, &y, &elim, &rd, u3, &w);
                if let Some(u) = guess.and_then(|g| {
                    let u = if reversed { reverse(g) } else { g };
                    self.polish(u, r, p, reversed)
                }) {
                    push_distinct(&mut solutions, u);
                    polished = Some(u);
                }
            }
            match polished {
                Some(_) => {}
                None if real => reasons.push(Uncertainty::CandidateFailed { t: re }),
                // A perturbed chain's extra roots need not be near a real solution.
                None if prep.perturbed => {}
                None => reasons.push(Uncertainty::UndecidedRoot { re, im }),
            }
            if real {
                real_roots += 1;
                if null.third < SHARED_NULL {
                    reasons.push(Uncertainty::SharedEliminationAngle { ratio: null.third });
                }
            } else if solutions.len() == before && polished.is_some() && !prep.perturbed {
                // A near-real pair that only reproduced a known solution: undecided.
                reasons.push(Uncertainty::UndecidedRoot { re, im });
            }
        }
        let near_pairs = roots
            .iter()
            .filter(|(re, im)| {
                let size = 1.0 + (re * re + im * im).sqrt();
                im.abs() > REAL_TOLERANCE * size && im.abs() <= NEAR_REAL_TOLERANCE * size
            })
            .count();
        // On a perturbed chain several roots may polish to one solution (module docs).
        if solutions.len() < real_roots && near_pairs == 0 && !prep.perturbed {
            reasons.push(Uncertainty::MergedRoots);
        }
        General6rAnswer {
            certified: reasons.is_empty(),
            solutions,
            reasons,
            reversed,
            perturbed: prep.perturbed,
        }
    }

    /// Newton on the full forward kinematics of the original chain from `u` (original
    /// variables), target given in the (scaled) frame of the orientation used; returns the
    /// wrapped solution if it verifies to [`VERIFY_TOLERANCE`].
    #[inline(never)]
    fn polish(&self, u: [f64; 6], r: &M3, p: &V3, reversed: bool) -> Option<[f64; 6]> {
        // The original target (unscaled, forward orientation).
        let (rt, pt) = if reversed {
            let rt = elimination::transpose(r);
            (rt, mv(&rt, p).map(|v| -v * self.scale))
        } else {
            (*r, p.map(|v| v * self.scale))
        };
        let ch = &self.original;
        let mut u = u;
        let mut previous = f64::INFINITY;
        for iteration in 0..40 {
            let (rf, pf, j) = fk_jacobian(ch, &u);
            let ep = sub(&pt, &pf);
            let mut er = [0.0; 3];
            for k in 0..3 {
                let a = [rf[0][k], rf[1][k], rf[2][k]];
                let b = [rt[0][k], rt[1][k], rt[2][k]];
                let cr = cross(&a, &b);
                for i in 0..3 {
                    er[i] += 0.5 * cr[i];
                }
            }
            let e = Vector6::new(ep[0], ep[1], ep[2], er[0], er[1], er[2]);
            let err = e.amax();
            if err < 1e-15 * (1.0 + self.scale) {
                break;
            }
            // At the rounding level the error stops falling: further steps only cost time.
            // But at a singular solution (a multiple root, e.g. at a home pose) Newton
            // converges linearly, the residual falling by a steady factor of about 0.25 (double
            // root) to 0.37 per step, and stopping at a residual of 1e-12 would leave the
            // joints about 1e-6 off (starts from different roots then give near-copies of one
            // solution that no deduplication merges): such steps go on to the rounding floor,
            // which brings the joints to about 1e-8. At the floor the ratio is about 1.
            if err < 1e-12 * (1.0 + self.scale) && err > 0.4 * previous {
                break;
            }
            previous = err;
            // A candidate near a solution converges quadratically; one still far after 12
            // steps is not near one (it fails verification below either way).
            if iteration >= 12 && e.amax() > 1e-4 * (1.0 + self.scale) {
                break;
            }
            let step = eigen::solve6(&j, &e);
            let limit = step.amax();
            let k = if limit > 0.5 { 0.5 / limit } else { 1.0 };
            for i in 0..6 {
                u[i] += k * step[i];
            }
        }
        let u = u.map(wrap);
        let (rf, pf) = ch.fk(&u);
        let pos = sub(&pf, &pt).iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let ori = (0..3)
            .flat_map(|i| (0..3).map(move |k| (i, k)))
            .fold(0.0f64, |m, (i, k)| m.max((rf[i][k] - rt[i][k]).abs()));
        (pos <= VERIFY_TOLERANCE && ori <= VERIFY_TOLERANCE).then_some(u)
    }
}

/// A singular value of `M(t)` below this fraction of the largest counts as a null direction:
/// two directions mean two solutions share the elimination angle (handled), three are
/// reported as [`Uncertainty::SharedEliminationAngle`].
pub const SHARED_NULL: f64 = 1e-7;

/// Monomial vectors to back-substitute from: the null vector, and when the null space is
/// two-dimensional (two solutions with one elimination angle, `v_a`, `v_b`), the vectors
/// recovered from the shift structure `w[3(a+1)+b] = x4 w[3a+b]` of monomial vectors: with
/// `W = [n0 n1]`, `S1 W c = x4 S0 W c` is solved in least squares as a 2×2 eigenproblem;
/// the two singular vectors themselves are tried too.
#[inline(never)]
fn candidate_vectors(null: &eigen::NullSpace) -> Vec<[f64; 12]> {
    let mut out = vec![null.first];
    if null.second >= SHARED_NULL {
        return out;
    }
    out.push(null.next);
    let w = [null.first, null.next];
    // Least squares G = (S0 W)⁺ (S1 W), 9×2 each.
    let mut s0 = [[0.0; 2]; 9];
    let mut s1 = [[0.0; 2]; 9];
    for a in 0..3 {
        for b in 0..3 {
            for k in 0..2 {
                s0[3 * a + b][k] = w[k][3 * a + b];
                s1[3 * a + b][k] = w[k][3 * (a + 1) + b];
            }
        }
    }
    let mut n = [[0.0; 2]; 2];
    let mut rhs = [[0.0; 2]; 2];
    for r in 0..9 {
        for i in 0..2 {
            for j in 0..2 {
                n[i][j] += s0[r][i] * s0[r][j];
                rhs[i][j] += s0[r][i] * s1[r][j];
            }
        }
    }
    let det = n[0][0] * n[1][1] - n[0][1] * n[1][0];
    if det.abs() < 1e-300 {
        return out;
    }
    let inv = [
        [n[1][1] / det, -n[0][1] / det],
        [-n[1][0] / det, n[0][0] / det],
    ];
    let g: [[f64; 2]; 2] = std::array::from_fn(|i| {
        std::array::from_fn(|j| inv[i][0] * rhs[0][j] + inv[i][1] * rhs[1][j])
    });
    let tr = g[0][0] + g[1][1];
    let dg = g[0][0] * g[1][1] - g[0][1] * g[1][0];
    let disc = tr * tr - 4.0 * dg;
    if disc < 0.0 {
        return out;
    }
    for sign in [-1.0, 1.0] {
        let lambda = 0.5 * (tr + sign * disc.sqrt());
        // (G − λ I) c = 0.
        let c = if (g[0][1].abs() + (lambda - g[0][0]).abs())
            >= (g[1][0].abs() + (lambda - g[1][1]).abs())
        {
            [g[0][1], lambda - g[0][0]]
        } else {
            [lambda - g[1][1], g[1][0]]
        };
        out.push(std::array::from_fn(|k| c[0] * w[0][k] + c[1] * w[1][k]));
    }
    out
}

/// `Σ(u3) = N P'(u3)` (6×9 for each of `P0', Pc, Ps`): the six rows `n` of the left null
/// space of the right-hand block applied to the left side, where `P0'` is `P0` with the
/// constant right column `y[·][0]` moved to the left. Accumulated over the 14 equations in
/// order, row by row, so that the inner loop runs over the 9 contiguous monomials.
#[inline(never)]
fn project(n: &[[f64; 14]; 6], left: &LeftSide, y: &[[f64; 9]; 14]) -> [[[f64; 9]; 6]; 3] {
    let mut s = [[[0.0; 9]; 6]; 3];
    for k in 0..3 {
        for i in 0..6 {
            let out = &mut s[k][i];
            for e in 0..14 {
                let w = n[i][e];
                let row = &left.p[k][e];
                for col in 0..9 {
                    out[col] += w * row[col];
                }
                if k == 0 {
                    // P0'[e][0] = P0[e][0] − y[e][0].
                    out[0] -= w * y[e][0];
                }
            }
        }
    }
    s
}

/// `A, B, C` (12×12, row-major) of `M(t) = A t² + B t + C`.
type Pencil = ([f64; 144], [f64; 144], [f64; 144]);

/// `A, B, C` of `M(t)` for the offset with `(cos φ, sin φ) = (cp, sp)`.
#[inline(never)]
fn pencil(s: &[[[f64; 9]; 6]; 3], cp: f64, sp: f64) -> Pencil {
    let mut a = [[0.0; 9]; 6];
    let mut b = [[0.0; 9]; 6];
    let mut c = [[0.0; 9]; 6];
    for i in 0..6 {
        for col in 0..9 {
            let s0 = s[0][i][col];
            let sc = cp * s[1][i][col] + sp * s[2][i][col];
            let ss = -sp * s[1][i][col] + cp * s[2][i][col];
            a[i][col] = s0 - sc;
            b[i][col] = 2.0 * ss;
            c[i][col] = s0 + sc;
        }
    }
    let conv = |m: [[f64; 9]; 6]| expand12(&m.map(|r| to_half_angle(&r)));
    (conv(a), conv(b), conv(c))
}

fn add_pencil(a: &[f64; 144], b: &[f64; 144], c: &[f64; 144], t: f64) -> [f64; 144] {
    std::array::from_fn(|k| (a[k] * t + b[k]) * t + c[k])
}

/// The elimination of the right-hand monomials: a column-pivoted QR of the 14×8 block `Y'`
/// of the 8 non-constant right columns of `y`, its numerical rank and six rows spanning (part
/// of) its left null space: the last columns of `Q`, combined by a fixed pseudo-random matrix
/// when the null space is larger than 6 (rank-deficient right side).
struct RightElimination {
    qr: eigen::Qr<14, 8>,
    rank: usize,
    rows: [[f64; 14]; 6],
}

/// A pivot of the QR of `Y'` below this fraction of the largest counts as zero (rank).
const RIGHT_RANK_TOLERANCE: f64 = 1e-10;

#[inline(never)]
fn right_elimination(y: &[[f64; 9]; 14]) -> RightElimination {
    let block: [[f64; 8]; 14] = std::array::from_fn(|e| std::array::from_fn(|c| y[e][c + 1]));
    let qr = eigen::Qr::<14, 8>::new(block);
    let r0 = qr.diag(0);
    let rank = (0..8)
        .take_while(|&k| qr.diag(k) > RIGHT_RANK_TOLERANCE * r0)
        .count();
    let column = |k: usize| qr.q(std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 }));
    let mut rows = [[0.0; 14]; 6];
    if rank == 8 {
        for (r, row) in rows.iter_mut().enumerate() {
            *row = column(8 + r);
        }
    } else {
        let null: Vec<[f64; 14]> = (rank..14).map(column).collect();
        let mut rng = 0x9E37_79B9_7F4A_7C15u64;
        for row in rows.iter_mut() {
            for v in &null {
                rng = rng
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let wgt = ((rng >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0;
                for e in 0..14 {
                    row[e] += wgt * v[e];
                }
            }
        }
    }
    RightElimination { qr, rank, rows }
}

impl RightElimination {
    /// Least-squares solution `x` (8 entries) of `Y' x = rhs` (the basic solution on the
    /// numerical rank when `Y'` is rank-deficient).
    fn solve(&self, rhs: &[f64; 14]) -> [f64; 8] {
        let c = self.qr.qt(*rhs);
        let mut z = [0.0; 8];
        for i in (0..self.rank).rev() {
            let mut s = c[i];
            for j in i + 1..self.rank {
                s -= self.qr.r(i, j) * z[j];
            }
            z[i] = s / self.qr.r(i, i);
        }
        let mut x = [0.0; 8];
        for (k, &p) in self.qr.perm.iter().enumerate() {
            x[p] = z[k];
        }
        x
    }
}

/// Joint angles from a root: `u4, u5` from the null vector `w` (entries `x4^a x5^b` at
/// `3 a + b`), `u1, u2` from the right-hand linear system, `u6` from the orientation.
#[inline(never)]
fn back_substitute(
    chain: &Chain,
    left: &LeftSide,
    y: &[[f64; 9]; 14],
    elim: &RightElimination,
    rd: &M3,
    u3: f64,
    w: &[f64; 12],
) -> Option<[f64; 6]> {
    // tan(u4/2) = w[a+1][b] / w[a][b] for the best-scaled pair, likewise u5.
    let mut best = (0.0, 0.0, 0.0);
    for a in 0..3 {
        for bb in 0..3 {
            let (num, den) = (w[3 * (a + 1) + bb], w[3 * a + bb]);
            let mag = num * num + den * den;
            if mag > best.0 {
                best = (mag, num, den);
            }
        }
    }
    let u4 = 2.0 * best.1.atan2(best.2);
    let mut best = (0.0, 0.0, 0.0);
    for a in 0..4 {
        for bb in 0..2 {
            let (num, den) = (w[3 * a + bb + 1], w[3 * a + bb]);
            let mag = num * num + den * den;
            if mag > best.0 {
                best = (mag, num, den);
            }
        }
    }
    let u5 = 2.0 * best.1.atan2(best.2);
    let m45 = monomials(u4, u5);
    let (s3, c3) = u3.sin_cos();
    let mut rhs = [0.0; 14];
    for (e, r) in rhs.iter_mut().enumerate() {
        let mut v = -y[e][0];
        for col in 0..9 {
            let pcoef = left.p[0][e][col] + c3 * left.p[1][e][col] + s3 * left.p[2][e][col];
            v += pcoef * m45[col];
        }
        *r = v;
    }
    let m12 = elim.solve(&rhs);
    // m12 (without the constant) at index k − 1 for monomial k = 3 i + j.
    let u1 = m12[5].atan2(m12[2]);
    let u2 = m12[1].atan2(m12[0]);
    // u6: rot(h6, u6) = (R1 … R5)ᵀ R_d.
    let mut r = rot(&chain.h[0], u1);
    for (h, uk) in chain.h[1..5].iter().zip([u2, u3, u4, u5]) {
        r = mm(&r, &rot(h, uk));
    }
    let r6 = mtm(&r, rd);
    let h6 = chain.h[5];
    let e = perpendicular(&h6);
    let re = mv(&r6, &e);
    let u6 = dot(&h6, &cross(&e, &re)).atan2(dot(&e, &re));
    let u = [u1, u2, u3, u4, u5, u6];
    u.iter().all(|v| v.is_finite()).then_some(u)
}

/// A unit vector perpendicular to the unit vector `h`.
fn perpendicular(h: &V3) -> V3 {
    let t = if h[0].abs() < 0.6 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let c = cross(h, &t);
    let n = dot(&c, &c).sqrt();
    c.map(|v| v / n)
}

/// Forward kinematics and the geometric Jacobian (linear rows 0–2 at the tip, angular rows
/// 3–5), base frame.
#[inline(never)]
fn fk_jacobian(ch: &Chain, u: &[f64; 6]) -> (M3, V3, Matrix6<f64>) {
    let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut p = ch.p[0];
    let mut axes = [[0.0; 3]; 6];
    let mut points = [[0.0; 3]; 6];
    for i in 0..6 {
        axes[i] = mv(&r, &ch.h[i]);
        points[i] = p;
        r = mm(&r, &rot(&ch.h[i], u[i]));
        p = elimination::add(&p, &mv(&r, &ch.p[i + 1]));
    }
    let mut j = Matrix6::zeros();
    for i in 0..6 {
        let lin = cross(&axes[i], &sub(&p, &points[i]));
        for k in 0..3 {
            j[(k, i)] = lin[k];
            j[(k + 3, i)] = axes[i][k];
        }
    }
    (mm(&r, &ch.r_6t), p, j)
}

fn reverse(mut u: [f64; 6]) -> [f64; 6] {
    u.reverse();
    u
}

/// Wraps an angle to `(−π, π]`.
fn wrap(a: f64) -> f64 {
    let mut x = a.rem_euclid(2.0 * PI);
    if x > PI {
        x -= 2.0 * PI;
    }
    x
}

/// Largest wrapped joint difference.
fn distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| wrap(x - y).abs())
        .fold(0.0, f64::max)
}

fn push_distinct(set: &mut Vec<[f64; 6]>, u: [f64; 6]) {
    if set.iter().all(|s| distance(s, &u) > 1e-7) {
        set.push(u);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The deflated eigenproblem returns the 24 roots of the full companion matrix minus the
    /// spurious `±i` (4 each): checked against the undeflated problem on seeded generic chains.
    #[test]
    fn deflation_removes_exactly_the_spurious_roots() {
        let mut seed = 0x1234_5678u64;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..10 {
            let mut h = [[0.0; 3]; 6];
            for hk in &mut h {
                let v = [next(), next(), next()];
                let n = dot(&v, &v).sqrt();
                *hk = v.map(|x| x / n);
            }
            let p = std::array::from_fn(|_| [next(), next(), next()]);
            let chain = Chain {
                h,
                p,
                r_6t: rot(&[0.0, 0.6, 0.8], 0.7),
            };
            let variant = Variant {
                chain,
                left: chain.left_side(),
                reversed: false,
                perturbed: false,
            };
            let prep = Prepared::new(&variant, 0);
            let defl = prep.deflation.as_ref().expect("a generic chain deflates");
            let u: [f64; 6] = std::array::from_fn(|_| 3.0 * next());
            let (r, pp) = chain.fk(&u);
            let (_, pr, z) = chain.reduce_pose(&r, &pp);
            let y = chain.right_side(&pr, &z);
            let elim = right_elimination(&y);
            let mut pk = prep.left.p;
            for (row, yrow) in pk[0].iter_mut().zip(&y) {
                row[0] -= yrow[0];
            }
            let s: [[[f64; 9]; 6]; 3] = std::array::from_fn(|k| {
                std::array::from_fn(|i| {
                    std::array::from_fn(|col| {
                        (0..14).map(|e| elim.rows[i][e] * pk[k][e][col]).sum()
                    })
                })
            });
            let (sp, cp) = OFFSETS[0].sin_cos();
            let (a, b, c) = pencil(&s, cp, sp);
            let (lu, rc) = eigen::factor_with_rcond(&a).unwrap();
            let full = eigen::quadratic_eigenvalues(&lu, rc, &b, &c, 1e-13, None).unwrap();
            let reduced = eigen::quadratic_eigenvalues(&lu, rc, &b, &c, 1e-13, Some(defl)).unwrap();
            assert_eq!(full.len(), 24);
            assert_eq!(reduced.len(), 16);
            let near = |x: &(f64, f64), y: &(f64, f64)| {
                ((x.0 - y.0).powi(2) + (x.1 - y.1).powi(2)).sqrt() < 1e-6 * (1.0 + x.0.abs())
            };
            for e in &reduced {
                assert!(full.iter().any(|f| near(f, e)), "{e:?} not a full root");
                assert!(!near(e, &(0.0, 1.0)) && !near(e, &(0.0, -1.0)));
            }
            // The full problem's roots are the reduced ones and ±i (multiple roots of order 4
            // are accurate to about ε^(1/4)).
            let spurious = full
                .iter()
                .filter(|f| f.0.abs() < 1e-2 && (f.1.abs() - 1.0).abs() < 1e-2)
                .count();
            assert_eq!(spurious, 8, "{full:?}");
        }
    }
}
