//! The complete solver: **every** real inverse-kinematics solution of a manipulator with the
//! offset DUJ wrist, by reducing the 6-equation system to a small problem in the regional
//! arm's variables and isolating all of its roots with a stated guarantee.
//!
//! # API
//! - [`solve_all`] / [`solve_all_detailed`]: every solution of one pose (the detailed form adds
//!   the reduction used, whether the root isolation is certified, and counters);
//! - [`fast_path_certificate`]: whether the iterative method is provably complete for a pose;
//! - [`CompleteSolver`]: the same three on a robot prepared once (use it for many poses: the
//!   free functions re-read the `[ik]` structure on every call).
//!
//! Every solution has [`Method::Complete`] (or [`Method::ClosedForm`] where the wrist
//! decouples), FK errors measured by [`verify`], revolute joints wrapped to `[−π, π)`.
//!
//! # The reduction (ERRATA, "the offset vector needs no wrist angles")
//! Let `{H}` be the DUJ wrist's last frame (the robot's last frame without its `[tool]`),
//! `P` its commanded origin and `ŷ` its commanded y axis, both in frame 0 (the frame before the
//! first DH row: the `[base]` transform is undone first). Every wrist configuration has
//! `P − P_F = L u` with `u = (K1, K2, c5 c6)` a unit vector and `ŷ = 2 τ u − ẑ_F`,
//! `τ = u·ẑ_F = c5 c6` (`|τ| ≤ 1`). So `ẑ_F + ŷ = 2τ u`: where `τ ≠ 0`,
//! `u = σ (ẑ_F + ŷ)/|ẑ_F + ŷ|` (the bisector; `σ = sign τ` the offset class) and, with
//! `c = L/(2τ)`,
//!
//! ```text
//! P_F = P − c (ẑ_F + ŷ),        ẑ_F · ŷ = 2τ² − 1;
//! ```
//!
//! where `τ = 0` (θ5 = ±90° or θ6 = ±90°), `ŷ = −ẑ_F` and `u` is *any* unit vector ⟂ `ẑ_F`:
//! the bisector form is 0/0 there, although at θ5 = ±90° the robot is regular (`det J` has
//! the factor `c6`, not `c5`, ERRATA). The solver therefore never divides by `τ` at or near
//! 0 (below), and takes the wrist from the offset direction the arm fixes,
//! `u = (P − P_F)/L`, by [`WristGeometry::solve_with_offset`] (`u·x_H = s5 c6`,
//! `u·z_H = −s6`, `u_z = c5 c6`), which is singular only at θ6 = ±90°, where θ5 is free (a
//! true continuum, reported as such). Per arm (reference variables of Tables A.2–A.6;
//! `v = 2τ P − L ŷ` and `_h` the horizontal part):
//! - **Cartesian, Cylindrical II** (`ẑ_F = ẑ_0` constant): `τ = σ|ẑ_0 + ŷ|/2`, two values, so
//!   `P_F` is explicit: 2 arm solutions × 2 wrist solutions (closed form). At `τ = 0` every
//!   `u ⟂ ẑ_0` works: a singular continuum (`det J ∝ c5` for these arms).
//! - **Cylindrical I** (`ẑ_F = (cθ, sθ, 0)`, `P_F = r ẑ_F + h ẑ_0`): `v_h = (2τ r + L) ẑ_F`, so
//!   `ẑ_F = s v_h/|v_h|` (`s = ±1`), `r = P·ẑ_F − L τ`, `h = P_z − L u_z` with
//!   `u_z = ŷ_z/(2τ)`, or `u_z = ±sqrt(1 − τ² − ρ²)` (`ρ = P·e⊥/L`) when `|τ| ≤ 1e-9`; the
//!   remaining condition is the **degree-6 polynomial**
//!   `4τ²(1 − τ²)|v_h|² − 4τ²|P_h × ŷ_h|² − ŷ_z²|v_h|² = 0` (the squared
//!   `(v_h·ŷ_h)² − (2τ² − 1)²|v_h|²` rewritten by Lagrange's identity so that no coefficient
//!   is a difference of near-equal numbers: the generating poses with θ5 = ±90° put a pair of
//!   roots at `τ ≈ ±1e-17`, which must come out with their signs).
//! - **Spherical** (`P_F = r ẑ_F`): the same with full vectors and no `ŷ_z²` term; the
//!   factor `4τ²` (the spurious double root `τ = 0`, `c = ∞`) divides out exactly, leaving the
//!   **quartic** `(1 − τ²)|v|² − |P × ŷ|²`, whose root `τ = 0` (θ5 = ±90°) is simple: at most
//!   4 values of `τ`, each giving the arm pair `(θ, φ)`, `(θ + π, π − φ)` — at most 16
//!   solutions. Roots are sought in `[−1 − 1e-6, 1 + 1e-6]` and clamped, so that the
//!   boundary `τ = ±1` (θ5 = 0 with θ6 = 0 or π) is not lost to the rounding of `p(±1)`.
//! - **Articulated** (Table A.6 with shoulder offset `L1`): two unknowns `(θ1, ψ = θ2 + θ3)` and
//!   `σ`. With `e = (c1, s1, 0)`, `e⊥ = (−s1, c1, 0)`, `ẑ_F = (c1 cψ, s1 cψ, sψ)`,
//!   `N = |ẑ_F + ŷ|`, `W = P − σ L (ẑ_F + ŷ)/N` (the forearm origin):
//!   `g1 = e⊥·W = e⊥·P − σL (e⊥·ŷ)/N` (W lies in the arm plane) and
//!   `g2 = [(e·W − L1 − L3 cψ)² + (W_z − L3 sψ)² − L2²] / (2 L2)` (the elbow closes); then
//!   `θ2 = atan2(W_z − L3 sψ, e·W − L1 − L3 cψ)`, `θ3 = ψ − θ2`. This *chart 1* is used where
//!   `N ≥ N0 = 2 sin(atan(r0)/2)`. Around `ẑ_F = −ŷ` (`N < N0`), *chart 2* blows the wrist
//!   singularity up: unknowns `(r, φ)` with `d = cos φ e_a + sin φ e_b` (`e_a, e_b ⟂ ŷ`),
//!   `s = sqrt(1 + r²)`, `ẑ_F = (−ŷ + r d)/s`, `m = (ẑ_F + ŷ)/r = (d + ŷ r/(s + 1))/s`,
//!   `u = ς m/|m|` (`ς = ±1`), `W = P − L u`, both shoulder branches `η = ±1`
//!   (`(c1, s1) = η ẑ_F,h/|ẑ_F,h|`, `cψ = η|ẑ_F,h|`), and the same `g1, g2`: everything is
//!   smooth through `r = 0`, where `u = ς d` sweeps the circle ⟂ `ŷ` — the τ = 0 family.
//!   `r0 = min(0.05, tan(α/2))` with `α` the angle of `ŷ` from the vertical, so that chart 2
//!   never contains a vertical forearm (θ1 undefined by `ẑ_F`); `r` ranges over
//!   `[−1.05 r0, 1.05 r0]`, so every point chart 1 leaves is strictly inside chart 2.
//!
//! Every root gives the arm variables in closed form and the wrist from `u`; every
//! candidate is polished by a few Newton steps on the full system and **verified by
//! forward kinematics** ([`verify`], [`Method::Complete`]; kept if it closes to
//! [`ACCEPT_TOLERANCE`]). Prismatic joint limits bound the domain (the cylindrical and
//! spherical `r ≥ 0`, as Table 1 and the reference data assume); revolute limits are only
//! reported (`within_limits`). Zero-offset DUJ robots and spherical wrists decouple exactly and
//! are delegated to [`closed_form::decoupled`], which is then complete.
//!
//! # The guarantee, and its assumptions
//! *Polynomial cases* (Cylindrical I, Spherical): all real roots in `τ ∈ [−1, 1]` are isolated
//! by the derivative-recursion method: the critical points of `p` (roots of `p'`, found
//! recursively the same way) split the interval into pieces on which `p` is monotone, so each
//! holds at most one root, found by bisection to the last bit whenever the computed signs at
//! its ends differ. A root of even multiplicity (a tangency, e.g. two solutions merging at the
//! workspace boundary) makes no sign change; it is reported when `|p|` at the critical point is
//! within 8× the a-priori Horner rounding bound. What can be missed: two distinct roots closer
//! than the rounding resolution of `p` (about `1e-8` in `τ` near a double root), which are
//! numerically one double root anyway (at `τ ≈ 0` both signs of `u_z` are tried, so the pair
//! `±ε` is not lost when merged).
//!
//! *Articulated, first*: [`CompleteSolver::solve`] eliminates `ψ` and `σ` exactly and
//! isolates every real root of one trigonometric polynomial of degree 6 in θ1 with a
//! certificate ([`crate::ik::articulated_poly`]; [`Reduction::ThetaPolynomial`]); each root is
//! polished on chart 1 below and finished as the subdivision's roots are. Arcs of θ1 where
//! the 1-D isolation cannot separate the roots of the polynomial (a window of about 2e-4 rad,
//! [`crate::ik::articulated_poly::Window`]; counted in [`CompleteSolve::polynomial_windows`])
//! are searched by the subdivision below restricted to the window: chart 1 only (regular
//! there, as `N = |ẑ_F + ŷ| ≥ |C| > 0` once `C = e⊥·ŷ` is proven nonzero on the window), the
//! offset class fixed by the sign of `A/C` where `A` keeps its sign, and ψ restricted to the
//! two intervals where equation (I) can hold (`cos(ψ − φ) = R`, enclosed in interval
//! arithmetic); the window search must be a proof within 400 boxes. A certified root whose
//! closed-form recovery is ill-conditioned (`Dt ≈ 0`) gets its ψ by Newton on chart 1 from
//! the two ψ of equation (I), kept only if θ1 stays in the root's bracket. Where that path
//! gives up (a window not resolved — in practice one containing a zero of `C`, i.e. a
//! solution within about 0.005 of the wrist singularity `c5 c6 = 0` —, a root at that
//! singularity, a root giving no FK-verified solution; the reason is in
//! [`CompleteSolve::polynomial_gave_up`]) the subdivision below runs instead;
//! [`CompleteSolver::solve_subdivision`] runs only the subdivision (the tests' oracle).
//!
//! *Articulated, hand's y axis vertical* (`|ŷ_h| ≤` [`VERTICAL_Y`]; the common pose of tasks
//! written in world axes, where the θ1 polynomial degenerates, `C ≡ 0`, and chart 2 is off):
//! θ1 is the azimuth of `P` or its opposite, and the offset direction's angle in the arm plane
//! is a root of one trigonometric polynomial of degree 2 per shoulder, isolated with a
//! certificate ([`crate::ik::articulated_vertical`]; [`Reduction::VerticalHand`]); the
//! vertical-forearm family (`N = 0`, below) in closed form. Certified when `|ŷ_h| ≤`
//! [`VERTICAL_SNAP`] (four units of rounding) and the family is not at a tangency. A larger
//! tilt goes to the subdivision, whose second chart is then [`ArtBand`] (regular at a
//! vertical forearm) — except where that chart would reach the first axis
//! ([`band_chart_applies`]), where a tilt up to [`VERTICAL_Y`] is solved as vertical,
//! polished on the pose, and said not to be certified. It gives up to the subdivision at a near-double root, with `P` on the first
//! axis, or at a continuum (θ6 = ±90°). Before it, a quarter of such poses hit the
//! subdivision's box cap (22 ms, not certified, some solutions lost).
//!
//! *Articulated, subdivision*: for each chart and label the domain is covered by boxes — chart 1 only on
//! the two arcs `|e⊥·P| ≤ L` in θ1 (exact: `e⊥·W = 0` and `W = P − L u`), the whole circle
//! when `P` is within `L` of the first axis — and subdivided with interval arithmetic
//! (outward-rounded to the last bit; `sin`/`cos` enclosures widened by `1e-15`, above libm's
//! error): a box is discarded when the interval enclosure of `g1` or `g2` excludes 0 (or, in
//! chart 1, when `N < N0` on the whole box: chart 2's), or when the Krawczyk operator
//! `K(X) = m − Y g(m) + (I − Y G'(X))(X − m)` misses it; it is **certified to hold exactly one
//! root** when `K(X)` lies in the interior of `X` (Krawczyk's theorem; `G'(X)` is the interval
//! Jacobian from forward-mode differentiation); otherwise it is contracted to `K(X) ∩ X` (if
//! that removes at least 10% of a side) or bisected along the coordinate of larger smear
//! `|∂g/∂x_k| · width_k`. The root of a certified box is found by Newton from the box centre. An
//! undecided box at most 0.2 rad wide also gets a Newton run (at most 64 per chart and label);
//! if Krawczyk certifies a small box around its limit (ε-inflation), that box is a
//! *uniqueness region*: its one root is recorded and every later box inside it is dropped
//! (it holds that root or none). If instead the Jacobian at the limit is numerically singular
//! (`|det| ≤ 1e-6 max|J|²`: solutions merging, e.g. the stretched arm with the wrist at
//! `c5 c6 = 0` of the home pose q = 0), no box around it can be certified and, before, the
//! boxes around it piled up to the cap (60 ms at q = 0); the limit is recorded as a root and
//! the box of half-width [`SINGULAR_RADIUS`] around it becomes a *singular region*: later
//! boxes inside it are dropped, and one that still reaches the minimal width within
//! `SINGULAR_RADIUS_MAX / 2` of its root (a root of higher order, flat at rounding level
//! farther out) grows it to twice that distance, up to [`SINGULAR_RADIUS_MAX`]. That is
//! not a proof inside the regions ([`CompleteSolve::singular_regions`]; the answer is not
//! certified and says why), and is one everywhere else (0.9–5.6 ms at the home-like poses of
//! the test `singular_home_poses_are_decided_outside_small_regions`, BENCHMARKS.md). Boxes that
//! reach [`MIN_BOX_WIDTH`] undecided are clustered and polished by Newton, and whatever
//! verifies is returned; [`CompleteSolve::certified`] is `false` then (near-double roots:
//! two solutions merging at a tangency or at an arm/coupled singularity). The work is capped
//! at [`MAX_BOXES`] boxes per pose; at the cap the boxes left get a Newton run from their
//! centres and the answer is not certified ([`CompleteSolve::capped`]). With `P` farther
//! than `L` from the first axis, chart 2 takes the arm plane from `W` instead of `ẑ_F`
//! ([`ArtBand`]), which keeps it regular at a vertical forearm and at its full width whatever
//! the tilt of `ŷ` (chart 2 proper must shrink to `tan(α/2)` around `−ŷ` to keep a vertical
//! forearm out, and chart 1 was left the region down to `N ≈ α`: at tilts of 1e-6–1e-4 rad
//! it hit the cap on up to a quarter of the poses, 10–35 ms); nearer the axis too where no
//! forearm origin of the chart is on the axis ([`band_chart_applies`]). Otherwise, if `ŷ` is
//! within `2e-7` rad of the vertical, chart 2 is off and a chart-1 box discarded for `N < 2e-7` also
//! makes the answer uncertified; the τ = 0 family is then a vertical forearm with the offset
//! horizontal, solved in closed form (the forearm origin on a horizontal circle around `P`,
//! the elbow closing for at most four `|W_h|`) so that its solutions are returned. A capped
//! subdivision with `ŷ` within [`NEAR_VERTICAL_Y`] of the vertical also polishes the
//! vertical-ŷ candidates, so that its uncertified answer holds their solutions.
//!
//! The initial chart-1 boxes are restricted a priori: on each θ1 arc (one shoulder branch)
//! only the `ψ` intervals its reachable elbows can take for a forearm origin within `L` of
//! `P` (the distance to the shoulder within `D₀ ± L`, its angle within `asin(L/D₀)`), and
//! chart 2 is skipped when the interval enclosure of `N` over every initial chart-1 box stays
//! above chart 1's threshold (no solution near the wrist singularity).
//! [`CompleteSolver::solve_full_domain`] runs the unrestricted search (a test checks both
//! agree on 1,000 poses, degenerate ones included). [`CompleteSolver::solve_except`] further
//! drops boxes lying wholly on arm branches whose solutions are known otherwise (the
//! fast-path certificate's contracting or unreachable branches, see
//! [`crate::ik::prepared::PreparedSolver`]).
//!
//! So: **with `certified`, every root of the reduced system is provably found** — there is
//! no excluded neighbourhood of `c5 c6 = 0` any more. Each root is one arm configuration and
//! carries the two wrist twins, which are returned if they close FK to [`ACCEPT_TOLERANCE`]
//! after polishing.
//!
//! *Singular continua* (not isolated, so not in [`CompleteSolve::solutions`]): a DUJ wrist at
//! θ6 = ±90° (θ5 free), the Cartesian / Cylindrical II arms at `c5 c6 = 0`, the spherical
//! arm's forearm on its first axis. An FK-verified representative of each is kept in
//! [`CompleteSolve::singular_continua`], and [`solve_all`] answers [`IkError::Singular`] for
//! such a pose (never `Unreachable`). Arm candidates with an undefined angle where no
//! representative closes FK are counted in [`CompleteSolve::singular_skipped`].
//!
//! # Cost (release build, `DhRobot` interpreter, [`crate::ik::solver::solve_all`], measured by
//! `degenerate_10000_poses_per_robot` in `kinematics/tests/ik_degenerate_props.rs`: 10,000
//! poses per robot, 30% with one or two joints at exactly 0, ±90° or 180°, all revolute joints
//! uniform in `[−π, π)`; each pose's time the minimum of 3 runs, on the 2-core development
//! machine while other builds ran)
//! Cartesian and Cylindrical II ≈ 5 µs median, 6 µs p99; Cylindrical I 16 µs median, 28 µs
//! p99; spherical 25 µs median, 28 µs p99 (an older run). Articulated, re-run 2026-12-15 with
//! the θ1 polynomial first and the band chart ([`ArtBand`]): 11 µs median, 1.95 ms p99, 7.9 ms
//! max (subdivision boxes: 0 median, 673 p99, 2,903 max; none hit [`MAX_BOXES`], none
//! uncertified; before the band chart 2.2 ms, 41 ms, 804, 9,512); the tail is the poses the
//! polynomial path leaves to the subdivision — this family's exact ±90° wrist angles put
//! solutions on the wrist singularity `c5 c6 = 0`, and exact 0 or 180° elbows put two
//! solutions within far less than a box width of each other (θ3 at the arm's elbow
//! singularity, regular for the whole robot because of the offset), where Krawczyk needs
//! boxes narrower than their separation (1–4 µs per box there, where the dual-interval
//! Jacobian is evaluated). On uniformly random poses the polynomial path answers all but
//! about one in 15,000 (30,720 poses measured: two, both with a solution within 0.002 of
//! `c5 c6 = 0`, 3.2–3.4 ms; every other pose at most 160 µs in
//! [`crate::ik::prepared::PreparedSolver::solve_all`], generated robot, minimum of 3). The
//! worst case per articulated pose is [`MAX_BOXES`] Krawczyk tests plus 256 leftover Newton
//! runs plus the FK checks of the candidates: about 20,000 × 4 µs ≈ 80 ms.
//! [`fast_path_certificate`] (≈ 0.2 µs, 1 µs articulated) tells a driver when the iterative
//! method is already complete.
//!
//! # When the fast path suffices
//! [`fast_path_certificate`] is a cheap sufficient condition under which the iterative method
//! (in its bisector form, one run per arm branch and offset class from the zero-offset guess)
//! provably finds every solution: the forearm origin of every solution lies on the sphere of
//! radius `L` around `P`; if, on the ball of radius `L` around `P`, every arm branch is either
//! regular (the closed-form arm inverse is smooth) or unreachable, and the fixed-point map
//! `W ↦ P − σ L n(ẑ_F(arm_b(W)))` has a Lipschitz bound `κ < 1` there, then each regular
//! (branch, σ) has exactly one solution and the iteration converges to it (Banach). The
//! certificate then states the exact solution count. See [`FastPathCertificate`].

use nalgebra::{Matrix2, Matrix4, Vector2, Vector3};

use crate::ik::articulated_poly;
use crate::ik::closed_form;
use crate::ik::numeric::{self, NumericOptions, insert_distinct};
use crate::ik::set::sort_lexicographic;
use crate::ik::structure::{ArmLengths, IkStructure, WristStructure, ik_structure};
use crate::ik::types::inverse_rigid;
use crate::ik::types::{
    Completeness, IkError, Method, Solution, ValidPose, rotation, translation, verify,
};
use crate::ik::wrist::WristGeometry;
use crate::interpreter::fixed_matrix;
use crate::model::{ArmSolver, JointKind};
use crate::robot::Kinematics;

/// A solution is returned only if forward kinematics closes to this, metres and radians.
pub const ACCEPT_TOLERANCE: f64 = 1e-9;

/// Margin of the fast-path certificate: it holds only if `|ẑ_F + ŷ| = 2|c5 c6|` stays above
/// twice this on the whole ball it reasons about (the complete solver itself excludes
/// nothing: `c5 c6 = 0` is handled by the second chart, see the module docs).
pub const MIN_C5C6: f64 = 1e-6;

/// Width (radians) below which an undecided box of the articulated subdivision is no longer
/// split but handed to Newton (see the module docs).
pub const MIN_BOX_WIDTH: f64 = 1e-11;

/// Cap on boxes per pose of the articulated subdivision (both charts, both offset classes):
/// the documented worst case of one articulated solve is this many Krawczyk tests (0.3–4 µs
/// each in release, so at most ≈ 80 ms) plus 256 Newton runs on the boxes left. Hitting it
/// makes the answer "not certified" ([`CompleteSolve::capped`]); in the 10,000-pose
/// degenerate-angle run the largest count was 11,104.
pub const MAX_BOXES: usize = 20_000;

/// How the complete solver reduced the problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduction {
    /// Zero offset or spherical wrist: the decoupled closed form, complete by itself.
    Decoupled,
    /// Cartesian / Cylindrical II: `τ` takes two explicit values.
    Explicit,
    /// Cylindrical I (degree 6) / Spherical (degree 4 after removing the spurious `τ²`):
    /// all real roots of a polynomial in `τ = c5 c6`.
    Polynomial {
        /// Degree of the polynomial whose real roots were isolated.
        degree: usize,
    },
    /// Articulated: interval subdivision + Krawczyk on `(θ1, θ2 + θ3)` for each offset class,
    /// and on the blow-up chart `(r, φ)` around the wrist singularity.
    Subdivision,
    /// Articulated: every real root of one trigonometric polynomial in θ1
    /// ([`crate::ik::articulated_poly`]), isolated with a certificate.
    ThetaPolynomial {
        /// Trigonometric degree of the polynomial.
        degree: usize,
    },
    /// Articulated with the hand's y axis vertical: θ1 is the azimuth of `P` or its
    /// opposite, and the offset direction's angle is a root of one trigonometric polynomial
    /// per shoulder ([`crate::ik::articulated_vertical`]), isolated with a certificate; the
    /// vertical-forearm family in closed form.
    VerticalHand {
        /// Trigonometric degree of the polynomial.
        degree: usize,
    },
}

impl std::fmt::Display for Reduction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Reduction::Decoupled => f.write_str("decoupled closed form"),
            Reduction::Explicit => f.write_str("explicit reduction"),
            Reduction::Polynomial { degree } => write!(f, "polynomial of degree {degree}"),
            Reduction::Subdivision => f.write_str("interval subdivision"),
            Reduction::ThetaPolynomial { degree } => {
                write!(f, "θ1 trigonometric polynomial of degree {degree}")
            }
            Reduction::VerticalHand { degree } => write!(
                f,
                "vertical hand y axis: offset-angle trigonometric polynomial of degree {degree}"
            ),
        }
    }
}

/// The complete solver's answer with its bookkeeping.
#[derive(Clone, Debug, PartialEq)]
pub struct CompleteSolve {
    /// Every verified solution (method [`Method::Complete`], or [`Method::ClosedForm`] on the
    /// decoupled path), distinct to [`numeric::DEDUPE_TOLERANCE`], sorted lexicographically.
    pub solutions: Vec<Solution>,
    /// How the problem was reduced.
    pub reduction: Reduction,
    /// Whether the root isolation is a proof (see the module docs): no undecided boxes, no
    /// cap hit. Always true for the decoupled, explicit and polynomial reductions.
    pub certified: bool,
    /// Roots of the reduced problem (before the prismatic-limit filter and FK verification).
    pub reduced_roots: usize,
    /// Roots found in certified (Krawczyk) boxes (articulated only).
    pub certified_roots: usize,
    /// Undecided minimal boxes handed to Newton (articulated only).
    pub unresolved_boxes: usize,
    /// Boxes processed (articulated only).
    pub boxes: usize,
    /// Candidates skipped at an arm or wrist singularity (continua, see the module docs).
    pub singular_skipped: usize,
    /// One FK-verified representative point of each singular continuum found (a DUJ wrist at
    /// θ6 = ±90°, where θ5 is free; the Cartesian / Cylindrical II arms at `c5 c6 = 0`; the
    /// spherical arm's forearm on its first axis). Not in [`CompleteSolve::solutions`], which
    /// holds the isolated solutions only; non-empty means the pose is singular.
    pub singular_continua: Vec<Solution>,
    /// Whether the articulated subdivision hit [`MAX_BOXES`] (then `certified` is false).
    pub capped: bool,
    /// Chart-1 boxes handed to the wrist-singularity chart (articulated only).
    pub excluded_by_n: usize,
    /// Articulated: why the θ1 polynomial ([`crate::ik::articulated_poly`]) was not used and
    /// the interval subdivision ran instead (`None` when it was used, or not tried).
    pub polynomial_gave_up: Option<String>,
    /// Articulated, θ1 polynomial used: arcs of θ1 it could not resolve (near-coincident
    /// roots of `H`) that were searched by the 2-D subdivision instead
    /// ([`crate::ik::articulated_poly::Window`]; their boxes are in [`CompleteSolve::boxes`]).
    pub polynomial_windows: usize,
    /// Articulated subdivision: roots at which the reduced Jacobian is numerically singular
    /// (solutions merging), each with a region of half-width [`SINGULAR_RADIUS`] in which
    /// further roots are not excluded (then `certified` is false).
    pub singular_regions: usize,
    /// Boxes dropped because they lie in a singular region.
    pub singular_boxes: usize,
    /// Largest half-width of a singular region (radians in each chart coordinate; 0 if none).
    pub singular_radius: f64,
    /// Why the answer is not certified, for checks the counters above do not describe (one
    /// sentence each; then `certified` is false).
    pub uncertified_reasons: Vec<String>,
}

impl CompleteSolve {
    /// No solution yet, certified until a check fails, every counter zero.
    fn empty(reduction: Reduction) -> Self {
        CompleteSolve {
            solutions: Vec::new(),
            reduction,
            certified: true,
            reduced_roots: 0,
            certified_roots: 0,
            unresolved_boxes: 0,
            boxes: 0,
            singular_skipped: 0,
            singular_continua: Vec::new(),
            capped: false,
            excluded_by_n: 0,
            polynomial_gave_up: None,
            polynomial_windows: 0,
            singular_regions: 0,
            singular_boxes: 0,
            singular_radius: 0.0,
            uncertified_reasons: Vec::new(),
        }
    }

    /// Whether [`CompleteSolve::solutions`] is certified to hold every real isolated
    /// solution ([`CompleteSolve::certified`]), and why not.
    pub fn completeness(&self) -> Completeness {
        if self.certified {
            return Completeness::certified();
        }
        let mut reasons = Vec::new();
        if self.capped {
            reasons.push(format!(
                "the complete solver ({}) hit its cap of {MAX_BOXES} boxes: solutions in the \
                 undecided boxes may be missing",
                self.reduction
            ));
        } else if self.unresolved_boxes > 0
            || (self.singular_regions == 0 && self.uncertified_reasons.is_empty())
        {
            reasons.push(format!(
                "the complete solver ({}) left {} minimal box(es) undecided (handed to \
                 Newton): a solution there may be missing",
                self.reduction, self.unresolved_boxes
            ));
        }
        if self.singular_regions > 0 {
            let elsewhere = if self.capped || self.unresolved_boxes > 0 {
                ""
            } else {
                ", everywhere else the search is a proof"
            };
            reasons.push(format!(
                "the complete solver ({}) found {} root(s) of the reduced system at which its \
                 Jacobian is singular (solutions merging: a singular configuration); other \
                 solutions within {:.0e} rad of them in the reduced unknowns are not \
                 excluded{elsewhere}",
                self.reduction, self.singular_regions, self.singular_radius
            ));
        }
        reasons.extend(self.uncertified_reasons.iter().cloned());
        Completeness {
            certified: false,
            reasons,
        }
    }

    /// The answer as [`solve_all`] gives it: the isolated solutions, or
    /// [`IkError::Singular`] when a singular continuum reaches the pose (the message counts
    /// the isolated solutions; [`CompleteSolve::solutions`] has them), or
    /// [`IkError::Unreachable`] when there is no solution (a proof when `certified`).
    pub fn into_result(self) -> Result<Vec<Solution>, IkError> {
        if let Some(rep) = self.singular_continua.first() {
            return Err(IkError::Singular(format!(
                "complete solver ({}): the pose is reached by {} singular continuum(s) of solutions, e.g. q = ({}) rad/m, besides {} isolated solution(s)",
                self.reduction,
                self.singular_continua.len(),
                rep.joints
                    .iter()
                    .map(|x| format!("{x:.6}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                self.solutions.len()
            )));
        }
        if self.solutions.is_empty() {
            return Err(IkError::Unreachable {
                reason: if self.certified {
                    format!(
                        "complete solver ({}, certified): no real solution",
                        self.reduction
                    )
                } else {
                    format!(
                        "complete solver ({}, not certified{}): no solution found, none proven absent",
                        self.reduction,
                        if self.capped { ", box cap hit" } else { "" }
                    )
                },
            });
        }
        Ok(self.solutions)
    }
}

// ---------------------------------------------------------------------------------------
// Interval arithmetic and forward-mode differentiation.
// ---------------------------------------------------------------------------------------

/// A closed interval `[lo, hi]`, outward-rounded after every operation.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Iv {
    lo: f64,
    hi: f64,
}

const ENTIRE: Iv = Iv {
    lo: f64::NEG_INFINITY,
    hi: f64::INFINITY,
};

impl Iv {
    fn new(lo: f64, hi: f64) -> Iv {
        Iv { lo, hi }
    }
    fn point(x: f64) -> Iv {
        Iv { lo: x, hi: x }
    }
    /// Rounds a computed `[lo, hi]` outward by one ulp (IEEE `+ − × ÷ sqrt` are correctly
    /// rounded, so this encloses the exact result).
    fn out(lo: f64, hi: f64) -> Iv {
        if lo.is_nan() || hi.is_nan() {
            ENTIRE
        } else {
            Iv {
                lo: lo.next_down(),
                hi: hi.next_up(),
            }
        }
    }
    fn mid(self) -> f64 {
        0.5 * self.lo + 0.5 * self.hi
    }
    fn width(self) -> f64 {
        self.hi - self.lo
    }
    fn contains_zero(self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }
    fn intersect(self, o: Iv) -> Option<Iv> {
        let lo = self.lo.max(o.lo);
        let hi = self.hi.min(o.hi);
        (lo <= hi).then_some(Iv { lo, hi })
    }
    fn strictly_inside(self, o: Iv) -> bool {
        self.lo > o.lo && self.hi < o.hi
    }
    fn is_finite(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }
}

/// `sin` over `[lo, hi]`, or `cos` if `cosine`: end values plus the extrema inside, widened
/// by `1e-15` (libm's error is below one ulp ≤ 1.2e-16 on `[−1, 1]`).
fn trig_enclosure(x: Iv, cosine: bool) -> Iv {
    use std::f64::consts::{FRAC_PI_2, PI, TAU};
    if !x.is_finite() || x.width() >= TAU {
        return Iv::new(-1.0, 1.0);
    }
    let f = |t: f64| if cosine { t.cos() } else { t.sin() };
    let (a, b) = (f(x.lo), f(x.hi));
    let (mut lo, mut hi) = (a.min(b), a.max(b));
    // Positions of the maximum and minimum modulo 2π.
    let (max_at, min_at) = if cosine {
        (0.0, PI)
    } else {
        (FRAC_PI_2, -FRAC_PI_2)
    };
    let hits = |c: f64| {
        let k = ((x.lo - c) / TAU - 1e-9).ceil();
        c + k * TAU <= x.hi + 1e-9
    };
    if hits(max_at) {
        hi = 1.0;
    }
    if hits(min_at) {
        lo = -1.0;
    }
    Iv::new((lo - 1e-15).max(-1.0), (hi + 1e-15).min(1.0))
}

/// The arithmetic the reduced residuals are written in: `f64`, intervals, and forward-mode
/// duals over either.
trait Num: Copy {
    fn cst(x: f64) -> Self;
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn div(self, o: Self) -> Self;
    fn sqr(self) -> Self;
    fn sqrt(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn neg(self) -> Self {
        Self::cst(0.0).sub(self)
    }
    fn scale(self, k: f64) -> Self {
        self.mul(Self::cst(k))
    }
    fn add_c(self, k: f64) -> Self {
        self.add(Self::cst(k))
    }
}

impl Num for f64 {
    fn cst(x: f64) -> Self {
        x
    }
    fn add(self, o: Self) -> Self {
        self + o
    }
    fn sub(self, o: Self) -> Self {
        self - o
    }
    fn mul(self, o: Self) -> Self {
        self * o
    }
    fn div(self, o: Self) -> Self {
        self / o
    }
    fn sqr(self) -> Self {
        self * self
    }
    fn sqrt(self) -> Self {
        self.max(0.0).sqrt()
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn neg(self) -> Self {
        -self
    }
}

impl Num for Iv {
    fn cst(x: f64) -> Self {
        Iv::point(x)
    }
    fn add(self, o: Self) -> Self {
        Iv::out(self.lo + o.lo, self.hi + o.hi)
    }
    fn sub(self, o: Self) -> Self {
        Iv::out(self.lo - o.hi, self.hi - o.lo)
    }
    fn mul(self, o: Self) -> Self {
        let (a, b, c, d) = (
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        );
        // A NaN product (0 × ∞) makes the sum NaN (as does ∞ − ∞, conservatively).
        if (a + b + c + d).is_nan() {
            return ENTIRE;
        }
        Iv::out(a.min(b).min(c.min(d)), a.max(b).max(c.max(d)))
    }
    fn scale(self, k: f64) -> Self {
        if k >= 0.0 {
            Iv::out(self.lo * k, self.hi * k)
        } else {
            Iv::out(self.hi * k, self.lo * k)
        }
    }
    fn div(self, o: Self) -> Self {
        if o.contains_zero() {
            return ENTIRE;
        }
        let p = [
            self.lo / o.lo,
            self.lo / o.hi,
            self.hi / o.lo,
            self.hi / o.hi,
        ];
        if p.iter().any(|x| x.is_nan()) {
            return ENTIRE;
        }
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Iv::out(lo, hi)
    }
    fn sqr(self) -> Self {
        let (a, b) = (self.lo * self.lo, self.hi * self.hi);
        if self.contains_zero() {
            Iv::new(0.0, a.max(b).next_up())
        } else {
            Iv::out(a.min(b), a.max(b))
                .intersect(Iv::new(0.0, f64::INFINITY))
                .unwrap_or(ENTIRE)
        }
    }
    fn sqrt(self) -> Self {
        // Only used on quantities that are mathematically >= 0.
        let lo = if self.lo > 0.0 {
            self.lo.sqrt().next_down().max(0.0)
        } else {
            0.0
        };
        let hi = self.hi.max(0.0).sqrt().next_up();
        Iv::new(lo, hi)
    }
    fn sin(self) -> Self {
        trig_enclosure(self, false)
    }
    fn cos(self) -> Self {
        trig_enclosure(self, true)
    }
    fn neg(self) -> Self {
        Iv::new(-self.hi, -self.lo)
    }
}

/// A value and its gradient with respect to two variables.
#[derive(Clone, Copy, Debug)]
struct Dual<T> {
    v: T,
    d: [T; 2],
}

impl<T: Num> Dual<T> {
    fn var(v: T, k: usize) -> Self {
        let mut d = [T::cst(0.0); 2];
        d[k] = T::cst(1.0);
        Dual { v, d }
    }
}

impl<T: Num> Num for Dual<T> {
    fn cst(x: f64) -> Self {
        Dual {
            v: T::cst(x),
            d: [T::cst(0.0); 2],
        }
    }
    fn add(self, o: Self) -> Self {
        Dual {
            v: self.v.add(o.v),
            d: [self.d[0].add(o.d[0]), self.d[1].add(o.d[1])],
        }
    }
    fn sub(self, o: Self) -> Self {
        Dual {
            v: self.v.sub(o.v),
            d: [self.d[0].sub(o.d[0]), self.d[1].sub(o.d[1])],
        }
    }
    fn mul(self, o: Self) -> Self {
        Dual {
            v: self.v.mul(o.v),
            d: [
                self.d[0].mul(o.v).add(self.v.mul(o.d[0])),
                self.d[1].mul(o.v).add(self.v.mul(o.d[1])),
            ],
        }
    }
    fn div(self, o: Self) -> Self {
        let v = self.v.div(o.v);
        // (a/b)' = (a' − (a/b) b') / b
        Dual {
            v,
            d: [
                self.d[0].sub(v.mul(o.d[0])).div(o.v),
                self.d[1].sub(v.mul(o.d[1])).div(o.v),
            ],
        }
    }
    fn sqr(self) -> Self {
        let two_v = self.v.scale(2.0);
        Dual {
            v: self.v.sqr(),
            d: [two_v.mul(self.d[0]), two_v.mul(self.d[1])],
        }
    }
    fn sqrt(self) -> Self {
        let v = self.v.sqrt();
        let two_v = v.scale(2.0);
        Dual {
            v,
            d: [self.d[0].div(two_v), self.d[1].div(two_v)],
        }
    }
    fn sin(self) -> Self {
        let c = self.v.cos();
        Dual {
            v: self.v.sin(),
            d: [self.d[0].mul(c), self.d[1].mul(c)],
        }
    }
    fn cos(self) -> Self {
        let s = self.v.sin().neg();
        Dual {
            v: self.v.cos(),
            d: [self.d[0].mul(s), self.d[1].mul(s)],
        }
    }
    fn scale(self, k: f64) -> Self {
        Dual {
            v: self.v.scale(k),
            d: [self.d[0].scale(k), self.d[1].scale(k)],
        }
    }
    fn add_c(self, k: f64) -> Self {
        Dual {
            v: self.v.add_c(k),
            d: self.d,
        }
    }
}

// ---------------------------------------------------------------------------------------
// Univariate polynomials (coefficients in ascending order).
// ---------------------------------------------------------------------------------------

fn poly_mul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn poly_sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    let n = a.len().max(b.len());
    (0..n)
        .map(|i| a.get(i).copied().unwrap_or(0.0) - b.get(i).copied().unwrap_or(0.0))
        .collect()
}

/// `p(x)` by Horner, with the a-priori rounding bound `γ_{2n} Σ |a_i| |x|^i`.
fn poly_eval(p: &[f64], x: f64) -> (f64, f64) {
    let mut v = 0.0;
    let mut m = 0.0;
    for c in p.iter().rev() {
        v = v * x + c;
        m = m * x.abs() + c.abs();
    }
    let u = f64::EPSILON / 2.0;
    let k = 2.0 * p.len() as f64;
    (v, m * k * u / (1.0 - k * u))
}

fn poly_deriv(p: &[f64]) -> Vec<f64> {
    p.iter()
        .enumerate()
        .skip(1)
        .map(|(i, c)| c * i as f64)
        .collect()
}

/// Every real root of `p` in `[lo, hi]`, ascending (see the module docs for the guarantee):
/// sign changes on the monotone pieces between critical points, bisected to the last bit,
/// plus critical points where `|p|` is within 8× its rounding bound (even-multiplicity roots).
fn real_roots(p: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    let mut p = p.to_vec();
    while p.len() > 1 && *p.last().unwrap_or(&1.0) == 0.0 {
        p.pop();
    }
    let mut roots = Vec::new();
    match p.len() {
        0 | 1 => return roots,
        2 => {
            let r = -p[0] / p[1];
            if r >= lo && r <= hi {
                roots.push(r);
            }
            return roots;
        }
        _ => {}
    }
    let crit = real_roots(&poly_deriv(&p), lo, hi);
    let mut pts = Vec::with_capacity(crit.len() + 2);
    pts.push(lo);
    pts.extend(crit.iter().copied().filter(|&c| c > lo && c < hi));
    pts.push(hi);
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let fa = poly_eval(&p, a).0;
        let fb = poly_eval(&p, b).0;
        if fa == 0.0 {
            roots.push(a);
            continue;
        }
        if fa.signum() == fb.signum() || fb == 0.0 {
            continue;
        }
        // Bisection to adjacent floats.
        let (mut x0, mut x1, mut f0) = (a, b, fa);
        for _ in 0..200 {
            let m = 0.5 * (x0 + x1);
            if m <= x0 || m >= x1 {
                break;
            }
            let fm = poly_eval(&p, m).0;
            if fm == 0.0 {
                x0 = m;
                x1 = m;
                break;
            }
            if fm.signum() == f0.signum() {
                x0 = m;
                f0 = fm;
            } else {
                x1 = m;
            }
        }
        roots.push(0.5 * (x0 + x1));
    }
    if poly_eval(&p, hi).0 == 0.0 {
        roots.push(hi);
    }
    for &c in &crit {
        let (v, bound) = poly_eval(&p, c);
        if v.abs() <= 8.0 * bound {
            roots.push(c);
        }
    }
    roots.sort_by(f64::total_cmp);
    roots.dedup_by(|a, b| (*a - *b).abs() <= 1e-14 * (1.0 + a.abs()));
    roots
}

// ---------------------------------------------------------------------------------------
// Robot set-up.
// ---------------------------------------------------------------------------------------

/// The forearm z axis and origin in frame 0 for reference-table variables `x` (see the module
/// docs); `None` for arms the reduction does not cover (PUMA).
fn forearm_reference(
    solver: ArmSolver,
    lengths: ArmLengths,
    x: &[f64; 3],
) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let ez = Vector3::z();
    Some(match (solver, lengths) {
        (ArmSolver::Cartesian, _) => (ez, Vector3::new(x[0], x[1], x[2])),
        (ArmSolver::Cylindrical1, _) => {
            let (s, c) = x[1].sin_cos();
            (
                Vector3::new(c, s, 0.0),
                Vector3::new(x[2] * c, x[2] * s, x[0]),
            )
        }
        (ArmSolver::Cylindrical2, _) => {
            let (s, c) = x[1].sin_cos();
            (ez, Vector3::new(x[2] * c, x[2] * s, x[0]))
        }
        (ArmSolver::Spherical, _) => {
            let (st, ct) = x[0].sin_cos();
            let (sp, cp) = x[1].sin_cos();
            let z = Vector3::new(ct * cp, st * cp, sp);
            (z, z * x[2])
        }
        (ArmSolver::Articulated, ArmLengths::Articulated { l1, l2, l3 }) => {
            let (s1, c1) = x[0].sin_cos();
            let (s2, c2) = x[1].sin_cos();
            let (sp, cp) = (x[1] + x[2]).sin_cos();
            let reach = l1 + l2 * c2 + l3 * cp;
            (
                Vector3::new(c1 * cp, s1 * cp, sp),
                Vector3::new(c1 * reach, s1 * reach, l2 * s2 + l3 * sp),
            )
        }
        _ => return None,
    })
}

/// A robot prepared for the complete solver: its `[ik]` structure read and checked once
/// (DH structure, and the reference forearm geometry cross-checked against the robot's own
/// forearm chain at two configurations), so that per-pose calls do no set-up work.
///
/// Frames and units as everywhere: poses `T_base_last` in metres, joints in radians /
/// metres; `[base]` and `[tool]` transforms are handled.
pub struct CompleteSolver<'a> {
    robot: &'a dyn Kinematics,
    structure: IkStructure,
    wrist: WristGeometry,
    /// Wrist offset `L`, metres (0 for a spherical wrist).
    l: f64,
    /// `frame0_T_base`, if the robot has a `[base]` transform.
    base_inv: Option<Matrix4<f64>>,
    /// `last_T_H`, if the robot has a `[tool]` transform.
    tool_inv: Option<Matrix4<f64>>,
}

/// A [`CompleteSolver`] without its robot reference: the owned data [`CompleteSolver::new`]
/// derives from the robot's model (`[ik]` structure, wrist, offset, base and tool inverses),
/// held by the per-robot cache ([`crate::ik::prepared::IkCache`]).
#[derive(Clone, Debug)]
pub(crate) struct CompleteParts {
    structure: IkStructure,
    wrist: WristGeometry,
    l: f64,
    base_inv: Option<Matrix4<f64>>,
    tool_inv: Option<Matrix4<f64>>,
}

impl std::fmt::Debug for CompleteSolver<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CompleteSolver")
            .field("robot", &self.robot.name())
            .field("arm", &self.structure.arm.solver)
            .field("l", &self.l)
            .finish()
    }
}

/// Everything the reduced solvers need about one robot and one target.
struct Setup<'s> {
    robot: &'s dyn Kinematics,
    structure: &'s IkStructure,
    wrist: &'s WristGeometry,
    /// Wrist offset `L`, metres.
    l: f64,
    /// `{H}` origin and y axis in frame 0.
    p: Vector3<f64>,
    y: Vector3<f64>,
    /// The commanded pose (robot base frame, last frame).
    target: Matrix4<f64>,
    /// `{H}` (the last frame without the tool) in the robot's base frame.
    t_h_base: Matrix4<f64>,
}

impl<'a> CompleteSolver<'a> {
    /// Prepares `robot`. Errors: [`IkError::Unsupported`] without an `[ik]` section, with a
    /// DH structure that does not match the named solvers, with an offset DUJ wrist on an arm
    /// the reduction does not cover (PUMA), or if the forearm chain disagrees with the named
    /// arm's reference geometry.
    pub fn new(robot: &'a dyn Kinematics) -> Result<Self, IkError> {
        let model = robot.model();
        let structure = ik_structure(model)
            .map_err(IkError::Unsupported)?
            .ok_or_else(|| {
                IkError::Unsupported(format!(
                    "robot `{}` has no [ik] section: the complete solver needs an arm/wrist split (use ik::numeric::many_start)",
                    model.name
                ))
            })?;
        let l = match structure.wrist {
            WristStructure::Duj { offset, .. } => offset,
            WristStructure::Spherical { .. } => 0.0,
        };
        let wrist = WristGeometry::from_robot(robot)?;
        let solver = CompleteSolver {
            robot,
            structure,
            wrist,
            l,
            base_inv: model.base.as_ref().map(|b| inverse_rigid(&fixed_matrix(b))),
            tool_inv: model.tool.as_ref().map(|t| inverse_rigid(&fixed_matrix(t))),
        };
        if l != 0.0 {
            solver.check_forearm()?;
        }
        Ok(solver)
    }

    /// The robot this solver was prepared for.
    pub fn robot(&self) -> &'a dyn Kinematics {
        self.robot
    }

    /// [`CompleteSolver::new`] through the robot's cache ([`Kinematics::ik_cache`]): the
    /// set-up runs on the robot's first call only (a failure is kept and returned again);
    /// later calls copy the prepared data. Without a cache, [`CompleteSolver::new`]. Same
    /// errors as [`CompleteSolver::new`].
    pub fn for_robot(robot: &'a dyn Kinematics) -> Result<Self, IkError> {
        match robot.ik_cache() {
            Some(cache) => Ok(Self::from_parts(robot, cache.complete_parts(robot)?)),
            None => Self::new(robot),
        }
    }

    /// What [`CompleteSolver::new`] read and checked, without the robot reference (for the
    /// per-robot cache, [`crate::ik::prepared::IkCache`]).
    pub(crate) fn to_parts(&self) -> CompleteParts {
        CompleteParts {
            structure: self.structure.clone(),
            wrist: self.wrist.clone(),
            l: self.l,
            base_inv: self.base_inv,
            tool_inv: self.tool_inv,
        }
    }

    /// The solver [`CompleteSolver::new`] gives for `robot`, rebuilt from the parts it
    /// computed for that same robot (a copy, no set-up). The caller guarantees that `parts`
    /// came from `robot` (the cache is owned by the robot: [`Kinematics::ik_cache`]).
    pub(crate) fn from_parts(robot: &'a dyn Kinematics, parts: &CompleteParts) -> Self {
        CompleteSolver {
            robot,
            structure: parts.structure.clone(),
            wrist: parts.wrist.clone(),
            l: parts.l,
            base_inv: parts.base_inv,
            tool_inv: parts.tool_inv,
        }
    }

    fn setup(&self, target: &Matrix4<f64>) -> Setup<'_> {
        // {H} = last · tool⁻¹, then into frame 0.
        let mut t_h = *target;
        if let Some(tool_inv) = &self.tool_inv {
            t_h *= tool_inv;
        }
        let t_h_base = t_h;
        if let Some(base_inv) = &self.base_inv {
            t_h = base_inv * t_h;
        }
        Setup {
            robot: self.robot,
            structure: &self.structure,
            wrist: &self.wrist,
            l: self.l,
            p: translation(&t_h),
            y: Vector3::new(t_h[(0, 1)], t_h[(1, 1)], t_h[(2, 1)]),
            target: *target,
            t_h_base,
        }
    }

    /// Cross-checks the reference forearm geometry against the robot's own forearm chain at
    /// two configurations (a cheap guard against a mis-declared `[ik]` section).
    fn check_forearm(&self) -> Result<(), IkError> {
        let arm = &self.structure.arm;
        let model = self.robot.model();
        for sample in [[0.31, -0.73, 0.52], [-1.9, 2.3, 0.87]] {
            let mut q = vec![0.0; self.robot.dof()];
            let mut x = [0.0; 3];
            for k in 0..3 {
                x[k] = sample[k];
                q[arm.joints[k]] = x[k] - arm.offsets[k];
            }
            let Some((z, p)) = forearm_reference(arm.solver, arm.lengths, &x) else {
                return Err(IkError::Unsupported(format!(
                    "complete solver: no reduction for an offset DUJ wrist on the {} arm of `{}`",
                    crate::schema::structure::arm_name(arm.solver),
                    model.name
                )));
            };
            let mut t = self
                .robot
                .forearm_unchecked(&q)
                .ok_or_else(|| IkError::Unsupported("no forearm chain".into()))?;
            if let Some(b) = &self.base_inv {
                t = b * t;
            }
            let z_chain = Vector3::new(t[(0, 2)], t[(1, 2)], t[(2, 2)]);
            let err = (z_chain - z).norm() + (translation(&t) - p).norm();
            if err.is_nan() || err >= 1e-9 {
                return Err(IkError::Unsupported(format!(
                    "complete solver: robot `{}`'s forearm chain does not match the {} reference geometry (error {err:.3e})",
                    model.name,
                    crate::schema::structure::arm_name(arm.solver)
                )));
            }
        }
        Ok(())
    }
}

/// One root of the reduced problem: reference arm variables, and whether it stands for a
/// continuum (a representative point of a singular family, not an isolated solution).
#[derive(Clone, Copy, Debug)]
struct Candidate {
    x: [f64; 3],
    continuum: bool,
}

impl Candidate {
    fn isolated(x: [f64; 3]) -> Self {
        Candidate {
            x,
            continuum: false,
        }
    }
}

/// Turns reduced roots into verified solutions. The wrist comes from the offset direction
/// `u = (P_H − P_F)/L` that the arm configuration itself fixes ([`WristGeometry::solve_with_offset`]),
/// never from `F_R_H` alone, so nothing divides by `c5 c6`: θ5 = ±90° is as regular as any
/// other angle. A candidate whose wrist is at θ6 = ±90° (θ5 free) is a singular continuum;
/// if a point of it closes FK it is recorded in [`CompleteSolve::singular_continua`].
fn finish(
    setup: &Setup<'_>,
    candidates: &[Candidate],
    stats: &mut CompleteSolve,
) -> Result<(), IkError> {
    let robot = setup.robot;
    let model = robot.model();
    let arm = &setup.structure.arm;
    let polish = NumericOptions {
        max_iterations: 6,
        position_tolerance: 1e-13,
        orientation_tolerance: 1e-13,
        respect_limits: false,
        ..NumericOptions::default()
    };
    let r_target = rotation(&setup.target);
    // {H}'s origin in the robot's base frame (the forearm chain is in that frame too).
    let p_h = translation(&setup.t_h_base);
    let accept = |s: &Solution| {
        s.position_error <= ACCEPT_TOLERANCE && s.orientation_error <= ACCEPT_TOLERANCE
    };
    let polished = |q: Vec<f64>| {
        let mut s = verify(robot, &setup.target, q, 0, Method::Complete);
        let rough = s.position_error > 1e-12 || s.orientation_error > 1e-12;
        if rough && let Ok(p) = numeric::solve(robot, &setup.target, &s.joints, &polish) {
            let better =
                p.position_error + p.orientation_error < s.position_error + s.orientation_error;
            // A jump to another solution is caught by the dedupe; the 1e-3 guard keeps the
            // polish local.
            if better && numeric::joint_distance(robot, &p.joints, &s.joints) < 1e-3 {
                s = verify(
                    robot,
                    &setup.target,
                    p.joints,
                    p.iterations,
                    Method::Complete,
                );
            }
        }
        s
    };
    for c in candidates {
        let mut q = vec![0.0; robot.dof()];
        let mut in_limits = true;
        for k in 0..3 {
            let j = arm.joints[k];
            let mut v = c.x[k] - arm.offsets[k];
            let joint = &model.joints[j];
            if joint.kind == JointKind::Revolute {
                v = crate::ik::types::wrap_angle(v);
            } else if let Some(l) = joint.limits
                && (v < l.min - 1e-12 || v > l.max + 1e-12)
            {
                in_limits = false;
            }
            q[j] = v;
        }
        if !in_limits || !q.iter().all(|v| v.is_finite()) {
            continue;
        }
        let Some(t_f) = robot.forearm_unchecked(&q) else {
            return Err(IkError::Unsupported("no forearm chain".into()));
        };
        let r_f = rotation(&t_f);
        let f_r_last = r_f.transpose() * r_target;
        let u_f = r_f.transpose() * (p_h - translation(&t_f)) / setup.l;
        match setup.wrist.solve_with_offset(&f_r_last, &u_f) {
            Ok(wrist) => {
                for w in wrist {
                    setup.wrist.scatter(&w.angles, &mut q);
                    let s = polished(q.clone());
                    if accept(&s) {
                        if c.continuum {
                            insert_distinct(
                                robot,
                                &mut stats.singular_continua,
                                s,
                                numeric::DEDUPE_TOLERANCE,
                            );
                        } else {
                            insert_distinct(
                                robot,
                                &mut stats.solutions,
                                s,
                                numeric::DEDUPE_TOLERANCE,
                            );
                        }
                    }
                }
            }
            Err(IkError::Singular(_)) => {
                // θ6 = ±90°: F_H_T does not depend on θ5. Check that the family is real
                // (a point with θ5 = 0 closes FK) before calling it a continuum.
                stats.singular_skipped += 1;
                let WristGeometry::Duj(duj) = setup.wrist else {
                    return Err(IkError::Unsupported(
                        "complete solver: offset path without a DUJ wrist".into(),
                    ));
                };
                let f_r_h = duj.hand_rotation(&f_r_last);
                let u = u_f.normalize();
                let z_h = Vector3::new(f_r_h[(0, 2)], f_r_h[(1, 2)], f_r_h[(2, 2)]);
                let s6 = -u.dot(&z_h);
                let e = z_h + 2.0 * s6 * u;
                let angles = [
                    e.y.atan2(e.x),
                    0.0,
                    std::f64::consts::FRAC_PI_2.copysign(s6),
                ];
                setup.wrist.scatter(&angles, &mut q);
                let s = polished(q.clone());
                if accept(&s) {
                    insert_distinct(
                        robot,
                        &mut stats.singular_continua,
                        s,
                        numeric::DEDUPE_TOLERANCE,
                    );
                }
            }
            Err(e) => return Err(e),
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Reduced solvers.
// ---------------------------------------------------------------------------------------

/// Below this `|ẑ_0 + ŷ| = 2|τ|` the Cartesian / Cylindrical II reduction is at `τ = 0`,
/// where `u` is any unit vector ⟂ `ẑ_0`: a true singular continuum of these robots
/// (`det J ∝ c5`, ERRATA).
const EXPLICIT_SINGULAR_N: f64 = 1e-9;

/// Cartesian and Cylindrical II: `ẑ_F = ẑ_0`, so `τ = σ|ẑ_0 + ŷ|/2` is explicit.
fn explicit(setup: &Setup<'_>, stats: &mut CompleteSolve) -> Vec<Candidate> {
    let mut out = Vec::new();
    let b = Vector3::z() + setup.y;
    let nb = b.norm();
    let singular = nb < EXPLICIT_SINGULAR_N;
    // At τ = 0 every u ⟂ ẑ_0 works: two representatives of the continuum.
    let dirs = if singular {
        [Vector3::x(), -Vector3::x()]
    } else {
        [b / nb, -b / nb]
    };
    for u in dirs {
        let w = setup.p - u * setup.l;
        stats.reduced_roots += 1;
        let x = match setup.structure.arm.solver {
            ArmSolver::Cartesian => [w.x, w.y, w.z],
            _ => {
                let r = w.x.hypot(w.y);
                if r < 1e-12 {
                    stats.singular_skipped += 1;
                    continue;
                }
                [w.z, w.y.atan2(w.x), r]
            }
        };
        out.push(Candidate {
            x,
            continuum: singular,
        });
    }
    out
}

/// How far outside `[−1, 1]` polynomial roots in `τ` are still taken (and clamped): the
/// boundary `τ = ±1` (θ5 = 0, θ6 ∈ {0, π}) is a simple root whose computed sign at the
/// endpoint is rounding noise.
const TAU_MARGIN: f64 = 1e-6;

/// Cylindrical I and spherical: the polynomial in `τ` (see the module docs), written without
/// cancellation so that roots at and near `τ = 0` are as accurate as any other, and the arm
/// recovered without dividing by `τ`: `r = P·ẑ_F − L τ` (`u·ẑ_F = τ`), and for Cylindrical I
/// `h = P_z − L u_z` with `u_z = ŷ_z / (2τ)`, or `u_z = ±sqrt(1 − τ² − ρ²)` (`ρ = P·e⊥/L`)
/// where `τ` is too small to divide by.
fn polynomial(setup: &Setup<'_>, stats: &mut CompleteSolve) -> (Vec<Candidate>, usize) {
    let (p, y, l) = (setup.p, setup.y, setup.l);
    let spherical = setup.structure.arm.solver == ArmSolver::Spherical;
    // v(τ) = 2τ P' − L y' with P', y' the full vectors (spherical) or horizontal parts.
    let (pp, yy) = if spherical {
        (p, y)
    } else {
        (Vector3::new(p.x, p.y, 0.0), Vector3::new(y.x, y.y, 0.0))
    };
    let (a, b, d) = (pp.dot(&yy), yy.norm_squared(), pp.norm_squared());
    // X² = |P' × y'|² = d b − a², as a cross product (no cancellation).
    let x2 = pp.cross(&yy).norm_squared();
    // |v|² = L² b − 4 L a τ + 4 d τ².
    let vv = [l * l * b, -4.0 * l * a, 4.0 * d];
    // (v·y')² − (2τ² − 1)² |v|² = 4τ²(1 − τ²)|v|² − 4τ² X² − y_z² |v|² (Lagrange's identity
    // and |y'|² = 1 − y_z²): every coefficient a product, none a difference of near-equal
    // terms. Spherical (y_z² term absent): the spurious double root τ = 0 divides out
    // exactly, leaving the quartic (1 − τ²)|v|² − X².
    let poly = if spherical {
        poly_sub(&poly_mul(&[1.0, 0.0, -1.0], &vv), &[x2])
    } else {
        let yz2 = y.z * y.z;
        let q = poly_sub(
            &poly_mul(&[0.0, 0.0, 4.0, 0.0, -4.0], &vv),
            &[0.0, 0.0, 4.0 * x2],
        );
        poly_sub(&q, &vv.map(|c| c * yz2))
    };
    let degree = poly.len() - 1;
    let mut out = Vec::new();
    for tau in real_roots(&poly, -1.0 - TAU_MARGIN, 1.0 + TAU_MARGIN) {
        let tau = tau.clamp(-1.0, 1.0);
        stats.reduced_roots += 1;
        let v = pp * (2.0 * tau) - yy * l;
        let nv = v.norm();
        if nv < 1e-14 {
            stats.singular_skipped += 1;
            continue;
        }
        let target = 2.0 * tau * tau - 1.0;
        for s in [1.0, -1.0] {
            // Keep the sign that solves the unsquared equation ẑ_F·ŷ = 2τ² − 1.
            let z = v * (s / nv);
            if (z.dot(&y) - target).abs() > 1e-6 {
                continue;
            }
            let r = p.dot(&z) - l * tau;
            if spherical {
                let zh = z.x.hypot(z.y);
                if zh < 1e-12 {
                    // Forearm on the first axis: θ free (det J ∝ cos φ), a continuum.
                    out.push(Candidate {
                        x: [0.0, z.z.atan2(zh), r],
                        continuum: true,
                    });
                    continue;
                }
                let theta = z.y.atan2(z.x);
                let phi = z.z.atan2(zh);
                out.push(Candidate::isolated([theta, phi, r]));
                out.push(Candidate::isolated([
                    theta + std::f64::consts::PI,
                    std::f64::consts::PI - phi,
                    r,
                ]));
            } else {
                let mut uz = Vec::with_capacity(2);
                if tau.abs() > 1e-9 {
                    uz.push(y.z / (2.0 * tau));
                } else {
                    // Both signs: the two roots ±ε of a near-double root at τ = 0 (one per
                    // sign of u_z) may have been merged; FK verification keeps the real ones.
                    let rho = (p.y * z.x - p.x * z.y) / l;
                    let m = (1.0 - tau * tau - rho * rho).max(0.0).sqrt();
                    uz.push(m);
                    if m > 0.0 {
                        uz.push(-m);
                    }
                }
                for u_z in uz {
                    out.push(Candidate::isolated([p.z - l * u_z, z.y.atan2(z.x), r]));
                }
            }
        }
    }
    (out, degree)
}

/// A 2-D reduced system of the articulated arm, evaluated in any [`Num`] arithmetic.
trait Chart {
    /// `(g1, g2)` at `(a, b)`, and a quantity whose interval upper bound below
    /// [`Chart::exclude_below`] discards a box (chart 1: `N = |ẑ_F + ŷ|`).
    fn residual<T: Num>(&self, a: T, b: T) -> ([T; 2], T);
    /// See [`Chart::residual`]; `-∞` for a chart that excludes nothing this way.
    fn exclude_below(&self) -> f64;
    /// Whether each coordinate is an angle (period 2π).
    fn periodic(&self) -> [bool; 2];
    /// Mask of arm branches (bit = branch index, [`crate::ik::arm`]) whose solutions are
    /// known by other means: a box every point of which is on one of them is dropped.
    fn skip(&self) -> u8 {
        0
    }
    /// The arm branch every point of `x` is on, if the interval signs of the shoulder
    /// (`e·W_h`) and the elbow (`K3 sψ − W_z cψ`, the sign of `sin θ3`) are strict on it.
    fn branch_of_box(&self, _x: &Box2) -> Option<usize> {
        None
    }

    fn value(&self, x: Vector2<f64>) -> Vector2<f64> {
        let ([g1, g2], _) = self.residual(x.x, x.y);
        Vector2::new(g1, g2)
    }

    fn jacobian(&self, x: Vector2<f64>) -> (Vector2<f64>, Matrix2<f64>) {
        let ([g1, g2], _) = self.residual(Dual::var(x.x, 0), Dual::var(x.y, 1));
        (
            Vector2::new(g1.v, g2.v),
            Matrix2::new(g1.d[0], g1.d[1], g2.d[0], g2.d[1]),
        )
    }

    /// Newton from `x`; `None` if it does not converge to a residual below `1e-12`.
    fn newton(&self, mut x: Vector2<f64>) -> Option<Vector2<f64>> {
        for _ in 0..40 {
            let (f, j) = self.jacobian(x);
            // Cramer's rule: the 2×2 system needs no pivoting machinery.
            let det = j[(0, 0)] * j[(1, 1)] - j[(0, 1)] * j[(1, 0)];
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            let dx = Vector2::new(
                (f.x * j[(1, 1)] - f.y * j[(0, 1)]) / det,
                (f.y * j[(0, 0)] - f.x * j[(1, 0)]) / det,
            );
            x -= dx;
            if !(x.x.is_finite() && x.y.is_finite()) {
                return None;
            }
            // Quadratic convergence: after a step below 1e-8 the error is at rounding level.
            if dx.amax() < 1e-8 {
                break;
            }
        }
        (self.value(x).amax() < 1e-12).then_some(x)
    }
}

/// Chart 1 of the articulated arm, unknowns `(θ1, ψ = θ2 + θ3)` and the offset class `σ`:
/// the offset is `σ L (ẑ_F + ŷ)/N`, regular where `N = |ẑ_F + ŷ| = 2|τ|` is not small. Used
/// where `N ≥` [`chart2_n`]; chart 2 ([`ArtNear`]) covers the rest.
struct Art {
    p: [f64; 3],
    y: [f64; 3],
    /// `σ L`.
    sl: f64,
    l1: f64,
    l2: f64,
    l3: f64,
    /// Boxes with `N` below this are chart 2's.
    n_min: f64,
    /// See [`Chart::skip`].
    skip: u8,
}

/// Branch index from the strict signs of the shoulder quantity `e·W_h` (positive: shoulder
/// 0) and the elbow quantity (positive: elbow 0), `None` if either interval contains 0.
fn branch_from_signs(shoulder: Iv, elbow: Iv) -> Option<usize> {
    let sign = |v: Iv| {
        if v.lo > 0.0 {
            Some(0)
        } else if v.hi < 0.0 {
            Some(1)
        } else {
            None
        }
    };
    Some(2 * sign(shoulder)? + sign(elbow)?)
}

impl Chart for Art {
    fn skip(&self) -> u8 {
        self.skip
    }
    /// `e·W = K3 + L1` with `K3 = e·W − L1`; elbow `K3 sψ − W_z cψ = D sin(ψ − β)`, positive
    /// on branch 0 (`ψ = β + acos(M/D)`).
    fn branch_of_box(&self, x: &Box2) -> Option<usize> {
        let [px, py, pz] = self.p;
        let [yx, yy, yz] = self.y;
        let (c1, s1) = (x[0].cos(), x[0].sin());
        let (cp, sp) = (x[1].cos(), x[1].sin());
        let n = c1
            .mul(cp)
            .add_c(yx)
            .sqr()
            .add(s1.mul(cp).add_c(yy).sqr())
            .add(sp.add_c(yz).sqr())
            .sqrt();
        if n.lo <= 0.0 {
            return None;
        }
        let k = Iv::point(self.sl).div(n);
        let ey = c1.scale(yx).add(s1.scale(yy));
        let kk = c1
            .scale(px)
            .add(s1.scale(py))
            .sub(k.mul(cp.add(ey)))
            .add_c(-self.l1);
        let zc = Iv::point(pz).sub(k.mul(sp.add_c(yz)));
        branch_from_signs(kk.add_c(self.l1), kk.mul(sp).sub(zc.mul(cp)))
    }
    fn residual<T: Num>(&self, t1: T, psi: T) -> ([T; 2], T) {
        let [px, py, pz] = self.p;
        let [yx, yy, yz] = self.y;
        let (c1, s1) = (t1.cos(), t1.sin());
        let (cp, sp) = (psi.cos(), psi.sin());
        let ey = c1.scale(yx).add(s1.scale(yy));
        // N = |ẑ_F + ŷ| as a sum of squares: tight near the wrist singularity ẑ_F = −ŷ,
        // where 2 + 2 ẑ_F·ŷ would lose its sign to interval overestimation.
        let n = c1
            .mul(cp)
            .add_c(yx)
            .sqr()
            .add(s1.mul(cp).add_c(yy).sqr())
            .add(sp.add_c(yz).sqr())
            .sqrt();
        let k = T::cst(self.sl).div(n);
        let g1 = c1
            .scale(py)
            .sub(s1.scale(px))
            .sub(k.mul(c1.scale(yy).sub(s1.scale(yx))));
        let kk = c1
            .scale(px)
            .add(s1.scale(py))
            .sub(k.mul(cp.add(ey)))
            .add_c(-self.l1);
        let zc = T::cst(pz).sub(k.mul(sp.add_c(yz)));
        let a = kk.sub(cp.scale(self.l3));
        let b = zc.sub(sp.scale(self.l3));
        let g2 = a
            .sqr()
            .add(b.sqr())
            .add_c(-self.l2 * self.l2)
            .scale(0.5 / self.l2);
        ([g1, g2], n)
    }
    fn exclude_below(&self) -> f64 {
        self.n_min
    }
    fn periodic(&self) -> [bool; 2] {
        [true, true]
    }
}

/// Half-width of chart 2 in its radial coordinate: chart 2 covers the forearm directions
/// within `atan(CHART2_R)` (2.9°) of `−ŷ`, i.e. `N <` [`chart2_n`]`(CHART2_R)` ≈ 0.05. (Of
/// 0.25, 0.1, 0.05 and 0.02, 0.05 gave the fewest boxes at the 99th percentile on degenerate
/// articulated poses: a wider chart 2 overestimates more, a narrower one leaves chart 1 the
/// `L/N²` curvature near the singularity.)
const CHART2_R: f64 = 0.05;

/// `N = |ẑ_F + ŷ|` on the boundary of chart 2 of radius `r`: `2 sin(atan(r)/2)`.
fn chart2_n(r: f64) -> f64 {
    2.0 * (0.5 * r.atan()).sin()
}

/// Chart 2 of the articulated arm: the blow-up of the wrist singularity `ẑ_F = −ŷ`
/// (`τ = c5 c6 = 0`, θ5 = ±90°), where chart 1 divides by `N → 0`. Unknowns `(r, φ)`:
/// with `d = cos φ e_a + sin φ e_b` (`e_a, e_b ⟂ ŷ`), `s = sqrt(1 + r²)`,
///
/// ```text
/// ẑ_F = (−ŷ + r d)/s,   m = (ẑ_F + ŷ)/r = (d + ŷ r/(s + 1))/s,   u = ς m/|m|,
/// ```
///
/// all smooth through `r = 0` (where `ẑ_F = −ŷ` and `u = ς d` sweeps the circle ⟂ `ŷ`, the
/// τ = 0 family), `ς = ±1` the chart's label (the offset class is `ς sign(r)`). Then
/// `W = P − L u`, the shoulder branch `η = ±1` gives `(c1, s1) = η ẑ_F,h/|ẑ_F,h|`,
/// `(cψ, sψ) = (η |ẑ_F,h|, ẑ_{F,z})`, and `g1 = e⊥·W`, `g2` the elbow closure as in chart 1.
/// Singular only where the forearm is vertical (`ẑ_F,h = 0`: θ1 undefined).
struct ArtNear {
    p: [f64; 3],
    y: [f64; 3],
    ea: [f64; 3],
    eb: [f64; 3],
    /// `ς L`.
    sl: f64,
    eta: f64,
    l1: f64,
    l2: f64,
    l3: f64,
    /// See [`Chart::skip`].
    skip: u8,
}

impl ArtNear {
    /// `(ẑ_F, W)` at `(r, φ)`. Since `d ⟂ ŷ`, `u = ς (d + h ŷ)/sqrt(1 + h²)` with
    /// `h = r/(s + 1)` (the `1/s` of `m` cancels): three divisions per evaluation.
    fn geometry<T: Num>(&self, r: T, phi: T) -> ([T; 3], [T; 3]) {
        let (cf, sf) = (phi.cos(), phi.sin());
        let s = r.sqr().add_c(1.0).sqrt();
        let inv_s = T::cst(1.0).div(s);
        let h = r.div(s.add_c(1.0));
        let k = T::cst(self.sl).div(h.sqr().add_c(1.0).sqrt());
        let mut z = [T::cst(0.0); 3];
        let mut w = [T::cst(0.0); 3];
        for i in 0..3 {
            let di = cf.scale(self.ea[i]).add(sf.scale(self.eb[i]));
            z[i] = r.mul(di).add_c(-self.y[i]).mul(inv_s);
            w[i] = T::cst(self.p[i]).sub(k.mul(di.add(h.scale(self.y[i]))));
        }
        (z, w)
    }
}

impl Chart for ArtNear {
    fn skip(&self) -> u8 {
        self.skip
    }
    /// With `e = η ẑ_F,h/|ẑ_F,h|`, `cψ = η|ẑ_F,h|`, `sψ = ẑ_z`: the shoulder sign is that of
    /// `η ẑ_F,h·W_h`, the elbow sign that of `(η ẑ_F,h·W_h − L1|ẑ_F,h|) ẑ_z − η W_z |ẑ_F,h|²`
    /// (`K3 sψ − W_z cψ` times `|ẑ_F,h| > 0`).
    fn branch_of_box(&self, x: &Box2) -> Option<usize> {
        let (z, w) = self.geometry(x[0], x[1]);
        let zh2 = z[0].sqr().add(z[1].sqr());
        let zh = zh2.sqrt();
        let zw = z[0].mul(w[0]).add(z[1].mul(w[1])).scale(self.eta);
        let elbow = zw
            .sub(zh.scale(self.l1))
            .mul(z[2])
            .sub(w[2].mul(zh2).scale(self.eta));
        branch_from_signs(zw, elbow)
    }
    /// `g1, g2` of the struct docs multiplied by `|ẑ_F,h| > 0` (same roots, no division:
    /// dividing interval enclosures by the small `|ẑ_F,h|` of a near-vertical forearm
    /// overestimates badly): `g1' = ẑ_x W_y − ẑ_y W_x` and
    /// `g2' = [|ẑ_F,h| (|W − L3 ẑ_F|² + L1² − L2²) − 2 L1 η (ẑ_F,h·W_h − L3 |ẑ_F,h|²)] / (2 L2)`
    /// (the elbow closure `|W − L1 e − L3 ẑ_F|² = L2²` with `e = η ẑ_F,h/|ẑ_F,h|`).
    fn residual<T: Num>(&self, r: T, phi: T) -> ([T; 2], T) {
        let (z, w) = self.geometry(r, phi);
        let zh2 = z[0].sqr().add(z[1].sqr());
        let zh = zh2.sqrt();
        let g1 = z[0].mul(w[1]).sub(z[1].mul(w[0]));
        let d = [
            w[0].sub(z[0].scale(self.l3)),
            w[1].sub(z[1].scale(self.l3)),
            w[2].sub(z[2].scale(self.l3)),
        ];
        let dd = d[0]
            .sqr()
            .add(d[1].sqr())
            .add(d[2].sqr())
            .add_c(self.l1 * self.l1 - self.l2 * self.l2);
        let zw = z[0].mul(w[0]).add(z[1].mul(w[1])).sub(zh2.scale(self.l3));
        let g2 = zh
            .mul(dd)
            .sub(zw.scale(2.0 * self.l1 * self.eta))
            .scale(0.5 / self.l2);
        ([g1, g2], T::cst(1.0))
    }
    fn exclude_below(&self) -> f64 {
        f64::NEG_INFINITY
    }
    fn periodic(&self) -> [bool; 2] {
        [false, true]
    }
}

/// Chart 2 with the arm plane taken from the forearm origin instead of the forearm: the
/// same unknowns `(r, φ)`, `ẑ_F` and `W` as [`ArtNear`], but `e = η W_h/|W_h|`, so that
/// `(cψ, sψ) = (η ẑ_F,h·W_h/|W_h|, ẑ_{F,z})`. A vertical forearm (`ẑ_F,h = 0`, where
/// [`ArtNear`]'s `e` is undefined and its `g1, g2` vanish together) is then a regular point:
/// it lies in every vertical plane, and the elbow closes or not. So the chart needs no
/// shrinking when `ŷ` is near the vertical ([`ArtNear`] must keep a vertical forearm out,
/// radius `tan(α/2)`, which left chart 1 the region down to `N ≈ α`: at tilts of 1e-6–1e-4
/// rad the subdivision hit its cap on up to a quarter of the poses), and it is also the
/// cheaper chart elsewhere (the poses with a solution at `c5 c6 = 0`, q5 = ±90°: median 0.81
/// against 0.97 ms, maximum 19 against 35 ms on 400 of them). Used wherever `P` is farther
/// than `L` from the first axis, so that `|W_h| ≥ ρ − L > 0` on the whole chart (the arm
/// plane is defined everywhere), or nearer where the chart keeps clear of the axis
/// ([`band_chart_applies`]); [`ArtNear`] otherwise.
struct ArtBand(ArtNear);

/// Whether [`ArtBand`] may serve as chart 2: no forearm origin `W = P − L u` of the chart is
/// on the first axis. True when `P` is farther than `L` from the axis (`|W_h| ≥ ρ − L`);
/// nearer, `W_h = 0` needs `u_h = P_h / L`, i.e. one of the two offset directions
/// `u* = (P_h/L, ±sqrt(1 − ρ²/L²))`, and the chart only holds offsets with `|u·ŷ| ≤ 0.027`
/// (`N = 2|u·ŷ|` below [`chart2_n`]`(1.053 CHART2_R)`), so `|u*·ŷ| > 0.1` for both keeps the
/// axis out with room for the boxes' overestimation. (Near the axis with `ŷ` tilted from
/// the vertical this is the case that hit the box cap with chart 2 proper shrunk.)
fn band_chart_applies(setup: &Setup<'_>) -> bool {
    let (p, y, l) = (setup.p, setup.y, setup.l);
    let rho = p.x.hypot(p.y);
    if rho > l * (1.0 + 1e-6) + 1e-9 {
        return true;
    }
    if l == 0.0 {
        return false;
    }
    let uz = (1.0 - (rho / l).powi(2)).max(0.0).sqrt();
    let uh_y = (p.x * y.x + p.y * y.y) / l;
    [uz, -uz].iter().all(|&z| (uh_y + z * y.z).abs() > 0.1)
}

impl ArtBand {
    /// `(η ẑ_F,h·W_h, |W_h|)`: `cψ |W_h|` and the distance of the forearm origin from axis 1.
    fn plane<T: Num>(&self, z: &[T; 3], w: &[T; 3]) -> (T, T) {
        let zw = z[0].mul(w[0]).add(z[1].mul(w[1])).scale(self.0.eta);
        (zw, w[0].sqr().add(w[1].sqr()).sqrt())
    }
}

impl Chart for ArtBand {
    fn skip(&self) -> u8 {
        self.0.skip
    }
    /// The shoulder is `η` itself (`e·W_h = η|W_h|`); the elbow sign is that of
    /// `K3 sψ − W_z cψ` with `K3 = η|W_h| − L1`, times `|W_h| > 0`.
    fn branch_of_box(&self, x: &Box2) -> Option<usize> {
        let (z, w) = self.0.geometry(x[0], x[1]);
        let (zw, wh) = self.plane(&z, &w);
        let elbow = wh
            .scale(self.0.eta)
            .add_c(-self.0.l1)
            .mul(wh)
            .mul(z[2])
            .sub(w[2].mul(zw));
        branch_from_signs(Iv::new(self.0.eta, self.0.eta), elbow)
    }
    /// `g1 = ẑ_x W_y − ẑ_y W_x` (`ẑ_F` in the vertical plane through `W`) and the elbow
    /// closure `|(η|W_h| − L1 − L3 cψ, W_z − L3 sψ)|² = L2²` over `2 L2`.
    fn residual<T: Num>(&self, r: T, phi: T) -> ([T; 2], T) {
        let a = &self.0;
        let (z, w) = a.geometry(r, phi);
        let (zw, wh) = self.plane(&z, &w);
        let g1 = z[0].mul(w[1]).sub(z[1].mul(w[0]));
        let reach = wh.scale(a.eta).add_c(-a.l1).sub(zw.div(wh).scale(a.l3));
        let up = w[2].sub(z[2].scale(a.l3));
        let g2 = reach
            .sqr()
            .add(up.sqr())
            .add_c(-a.l2 * a.l2)
            .scale(0.5 / a.l2);
        ([g1, g2], T::cst(1.0))
    }
    fn exclude_below(&self) -> f64 {
        f64::NEG_INFINITY
    }
    fn periodic(&self) -> [bool; 2] {
        [false, true]
    }
}

type Box2 = [Iv; 2];

/// Outcome of one Krawczyk test.
enum BoxFate {
    Excluded,
    /// Left to the other chart (chart 1: `N` below its threshold on the whole box).
    OtherChart,
    Unique(Vector2<f64>),
    Contract(Box2),
    /// Bisect, along the coordinate given if any (the larger smear `|∂g/∂x_k| · width_k`).
    Split(Option<usize>),
}

fn krawczyk<C: Chart>(art: &C, x: &Box2) -> BoxFate {
    // Cheap exclusion first (values only), then values and interval Jacobian.
    let ([f1, f2], n) = art.residual(x[0], x[1]);
    if !f1.contains_zero() || !f2.contains_zero() {
        return BoxFate::Excluded;
    }
    if n.hi < art.exclude_below() {
        return BoxFate::OtherChart;
    }
    if art.skip() != 0
        && let Some(b) = art.branch_of_box(x)
        && art.skip() & (1 << b) != 0
    {
        return BoxFate::Excluded;
    }
    let ([f1, f2], _) = art.residual(Dual::var(x[0], 0), Dual::var(x[1], 1));
    if !f1.v.contains_zero() || !f2.v.contains_zero() {
        return BoxFate::Excluded;
    }
    let jac = [[f1.d[0], f1.d[1]], [f2.d[0], f2.d[1]]];
    if jac.iter().flatten().any(|v| !v.is_finite()) {
        return BoxFate::Split(None);
    }
    let m = [x[0].mid(), x[1].mid()];
    let jm = Matrix2::new(
        jac[0][0].mid(),
        jac[0][1].mid(),
        jac[1][0].mid(),
        jac[1][1].mid(),
    );
    let Some(y) = jm.try_inverse() else {
        return BoxFate::Split(None);
    };
    if !y.iter().all(|v| v.is_finite()) {
        return BoxFate::Split(None);
    }
    let (fm, _) = art.residual(Iv::point(m[0]), Iv::point(m[1]));
    let dx = [x[0].sub(Iv::point(m[0])), x[1].sub(Iv::point(m[1]))];
    let mut k = [ENTIRE; 2];
    for i in 0..2 {
        // m_i − Σ_j Y_ij f_j(m) + Σ_j (δ_ij − Σ_l Y_il J_lj) dx_j
        let mut acc = Iv::point(m[i]);
        for (j, fmj) in fm.iter().enumerate() {
            acc = acc.sub(fmj.scale(y[(i, j)]));
        }
        for (j, dxj) in dx.iter().enumerate() {
            let mut c = Iv::point(if i == j { 1.0 } else { 0.0 });
            for (l, jl) in jac.iter().enumerate() {
                c = c.sub(jl[j].scale(y[(i, l)]));
            }
            acc = acc.add(c.mul(*dxj));
        }
        k[i] = acc;
    }
    if k[0].strictly_inside(x[0]) && k[1].strictly_inside(x[1]) {
        return BoxFate::Unique(Vector2::new(k[0].mid(), k[1].mid()));
    }
    match (k[0].intersect(x[0]), k[1].intersect(x[1])) {
        (Some(a), Some(b)) => {
            let shrink = (a.width() / x[0].width()).max(b.width() / x[1].width());
            if shrink < 0.9 {
                BoxFate::Contract([a, b])
            } else {
                let smear = |k: usize| {
                    let mag = |v: Iv| v.lo.abs().max(v.hi.abs());
                    mag(jac[0][k]).max(mag(jac[1][k])) * x[k].width()
                };
                BoxFate::Split(Some(if smear(0) >= smear(1) { 0 } else { 1 }))
            }
        }
        _ => BoxFate::Excluded,
    }
}

/// Roots of one chart over `boxes`, spending at most `*budget` boxes (decremented).
/// Returns the roots and whether the search was a proof (no undecided box, budget not hit).
fn subdivide<C: Chart>(
    chart: &C,
    boxes: Vec<Box2>,
    budget: &mut usize,
    region_tries: usize,
    stats: &mut CompleteSolve,
) -> (Vec<Vector2<f64>>, bool) {
    let mut stack = boxes;
    let mut roots: Vec<Vector2<f64>> = Vec::new();
    let mut unresolved: Vec<Vector2<f64>> = Vec::new();
    let mut certified = true;
    // Uniqueness regions: boxes proven (Krawczyk) to hold exactly one root, already found.
    // A box inside one of them holds that root or none, so it is dropped: this prunes the
    // crowd of boxes that otherwise pile up around every root before it is isolated.
    let mut regions: Vec<Box2> = Vec::new();
    // Singular regions: boxes of half-width [`SINGULAR_RADIUS`] around a root at which the
    // Jacobian is numerically singular (solutions merging, e.g. the stretched arm of a home
    // pose). Krawczyk can isolate no box around such a root, and without them the boxes
    // around it pile up to the cap; a box inside one is dropped, which is not a proof there.
    let mut singular: Vec<Box2> = Vec::new();
    let mut singular_roots: Vec<Vector2<f64>> = Vec::new();
    let mut newton_tries = 0;
    let periodic = chart.periodic();
    let inside_region = |x: &Box2, regions: &[Box2]| {
        regions.iter().any(|b| {
            (0..2).all(|k| {
                let shift = if periodic[k] {
                    std::f64::consts::TAU
                        * ((x[k].mid() - b[k].mid()) / std::f64::consts::TAU).round()
                } else {
                    0.0
                };
                b[k].lo + shift <= x[k].lo && x[k].hi <= b[k].hi + shift
            })
        })
    };
    while let Some(x) = stack.pop() {
        if inside_region(&x, &regions) {
            continue;
        }
        if inside_region(&x, &singular) {
            stats.singular_boxes += 1;
            certified = false;
            continue;
        }
        if *budget == 0 {
            // Cap hit: not a proof. Newton from the centres of the boxes left (those that
            // survive the cheap exclusion) still finds most roots.
            certified = false;
            stack.push(x);
            stats.capped = true;
            for b in stack.drain(..).take(MAX_LEFTOVER_NEWTON) {
                let ([f1, f2], n) = chart.residual(b[0], b[1]);
                if n.hi >= chart.exclude_below() && f1.contains_zero() && f2.contains_zero() {
                    unresolved.push(Vector2::new(b[0].mid(), b[1].mid()));
                }
            }
            break;
        }
        *budget -= 1;
        stats.boxes += 1;
        match krawczyk(chart, &x) {
            BoxFate::Excluded => {}
            BoxFate::OtherChart => stats.excluded_by_n += 1,
            BoxFate::Unique(guess) => {
                stats.certified_roots += 1;
                let inside = |r: &Vector2<f64>| {
                    (x[0].lo - 1e-12..=x[0].hi + 1e-12).contains(&r.x)
                        && (x[1].lo - 1e-12..=x[1].hi + 1e-12).contains(&r.y)
                };
                let centre = Vector2::new(x[0].mid(), x[1].mid());
                let root = [centre, guess]
                    .into_iter()
                    .filter_map(|s| chart.newton(s))
                    .find(inside)
                    .unwrap_or(guess);
                roots.push(root);
            }
            BoxFate::Contract(b) => stack.push(b),
            BoxFate::Split(dim) => {
                let (w0, w1) = (x[0].width(), x[1].width());
                // Try to isolate a root early: Newton from the centre, then Krawczyk on
                // small boxes around the limit (ε-inflation).
                if w0.max(w1) <= REGION_TRY_WIDTH && newton_tries < region_tries {
                    newton_tries += 1;
                    let centre = Vector2::new(x[0].mid(), x[1].mid());
                    if let Some(root) = chart.newton(centre) {
                        let probe = [Iv::point(root.x), Iv::point(root.y)];
                        if !inside_region(&probe, &regions) {
                            // The two smallest only matter next to a nearly singular (but
                            // regular) root, which must not be mistaken for a singular one.
                            for half in [
                                0.5 * w0.max(w1),
                                0.05 * w0.max(w1),
                                1e-3 * w0.max(w1),
                                1e-7,
                                1e-9,
                                1e-10,
                            ] {
                                let b = [
                                    Iv::new(root.x - half, root.x + half),
                                    Iv::new(root.y - half, root.y + half),
                                ];
                                if let BoxFate::Unique(_) = krawczyk(chart, &b) {
                                    stats.certified_roots += 1;
                                    roots.push(root);
                                    regions.push(b);
                                    break;
                                }
                            }
                            if !inside_region(&probe, &regions)
                                && !inside_region(&probe, &singular)
                                && singular.len() < MAX_SINGULAR_REGIONS
                                && is_singular_root(chart, root)
                            {
                                roots.push(root);
                                singular.push(square(root, SINGULAR_RADIUS));
                                singular_roots.push(root);
                                stats.singular_regions += 1;
                                stats.singular_radius = stats.singular_radius.max(SINGULAR_RADIUS);
                            }
                        }
                    }
                    if inside_region(&x, &regions) {
                        continue;
                    }
                    if inside_region(&x, &singular) {
                        stats.singular_boxes += 1;
                        certified = false;
                        continue;
                    }
                }
                if w0.max(w1) < MIN_BOX_WIDTH {
                    // Undecided next to a singular root: the function is flat at rounding
                    // level farther out than the region reached (a root of higher order);
                    // the region grows to twice this box's distance, up to
                    // [`SINGULAR_RADIUS_MAX`].
                    let c = Vector2::new(x[0].mid(), x[1].mid());
                    if let Some(k) = (0..singular.len()).find(|&k| {
                        chart_distance(periodic, singular_roots[k], c) <= 0.5 * SINGULAR_RADIUS_MAX
                    }) {
                        let r = (0.5 * singular[k][0].width())
                            .max(2.0 * chart_distance(periodic, singular_roots[k], c))
                            .min(SINGULAR_RADIUS_MAX);
                        singular[k] = square(singular_roots[k], r);
                        stats.singular_radius = stats.singular_radius.max(r);
                        stats.singular_boxes += 1;
                        certified = false;
                        continue;
                    }
                    stats.unresolved_boxes += 1;
                    certified = false;
                    unresolved.push(Vector2::new(x[0].mid(), x[1].mid()));
                    continue;
                }
                let wider = if w0 >= w1 { 0 } else { 1 };
                // The smear's choice, unless that side is already 1000× the thinner one.
                let k = match dim {
                    Some(k) if x[k].width() * 1e3 >= x[wider].width() => k,
                    _ => wider,
                };
                let m = x[k].mid();
                let mut a = x;
                let mut b = x;
                a[k] = Iv::new(x[k].lo, m);
                b[k] = Iv::new(m, x[k].hi);
                stack.push(a);
                stack.push(b);
            }
        }
    }
    // Undecided boxes: cluster, Newton, keep what converges (and the centres themselves:
    // FK verification decides).
    let mut clusters: Vec<Vector2<f64>> = Vec::new();
    for u in unresolved {
        if !clusters.iter().any(|c| (c - u).amax() < 1e-7) {
            clusters.push(u);
        }
    }
    for c in clusters {
        roots.push(chart.newton(c).unwrap_or(c));
    }
    (roots, certified)
}

/// Relative widening of the a-priori range `[D₀ − L, D₀ + L]` of a solution's distance from
/// the shoulder ([`psi_domain`], the fast-path certificate): far above the rounding of `D₀`.
const REACH_MARGIN: f64 = 1e-9;

/// Initial half-width (radians, in each chart coordinate) of the singular region around a
/// root at which the reduced Jacobian is numerically singular (module docs, *Articulated,
/// subdivision*): roots within it are not excluded. Far above the error of Newton's limit
/// at a double root (its steps halve the error there; it stops at a step below 1e-8).
pub const SINGULAR_RADIUS: f64 = 1e-6;

/// Largest half-width a singular region grows to (module docs): undecided minimal boxes
/// farther from every singular root are reported as undecided.
pub const SINGULAR_RADIUS_MAX: f64 = 1e-4;

/// The box of half-width `r` around `c`.
fn square(c: Vector2<f64>, r: f64) -> Box2 {
    [Iv::new(c.x - r, c.x + r), Iv::new(c.y - r, c.y + r)]
}

/// Max-norm distance of two chart points, angles (`periodic`) taken modulo 2π.
fn chart_distance(periodic: [bool; 2], a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    let d = |k: usize, x: f64| {
        if periodic[k] {
            crate::ik::types::wrap_angle(x).abs()
        } else {
            x.abs()
        }
    };
    d(0, a.x - b.x).max(d(1, a.y - b.y))
}

/// At most this many singular regions per chart and label.
const MAX_SINGULAR_REGIONS: usize = 8;

/// A reduced Jacobian whose determinant is below this times the square of its largest
/// entry counts as singular ([`is_singular_root`]).
const SINGULAR_DET: f64 = 1e-6;

/// Whether `x` (a Newton limit, residual below 1e-12) is a root at which the chart's
/// Jacobian is numerically singular: `|det| ≤` [`SINGULAR_DET`] `· max|J|²`.
fn is_singular_root<C: Chart>(chart: &C, x: Vector2<f64>) -> bool {
    let (_, j) = chart.jacobian(x);
    let scale = j.amax();
    let det = j[(0, 0)] * j[(1, 1)] - j[(0, 1)] * j[(1, 0)];
    scale.is_finite() && scale > 0.0 && det.abs() <= SINGULAR_DET * scale * scale
}

/// Boxes at most this wide (radians) that Krawczyk could not decide get a Newton run and an
/// ε-inflation test ([`subdivide`]'s uniqueness regions).
const REGION_TRY_WIDTH: f64 = 0.2;

/// At most this many such Newton runs per chart and label.
const MAX_REGION_TRIES: usize = 64;

/// Boxes left on the stack when [`MAX_BOXES`] is hit that still get a Newton run.
const MAX_LEFTOVER_NEWTON: usize = 256;

/// A generic window of the torus `(θ1, ψ)`, so no root sits on the cut at ±π by symmetry.
const SHIFT: [f64; 2] = [0.123_456_789, -0.234_567_891];

/// Chart 1's initial θ1 intervals when θ1 ranges over the whole circle.
const THETA_GRID: usize = 8;

/// Chart 1's initial ψ intervals.
const PSI_GRID: usize = 16;

/// Chart 1's initial ψ intervals (the whole circle, shifted by [`SHIFT`]).
fn psi_grid() -> Vec<Iv> {
    use std::f64::consts::PI;
    split_range(-PI + SHIFT[1], PI + SHIFT[1], PSI_GRID)
}

/// The boxes `θ1 × b` for the intervals `b` of `psi_ranges` that meet `domain` (all of them
/// for `None`). Whole boxes of the full-domain grid, so that every kept box is subdivided
/// exactly as in the full-domain search (no new box boundary near a root).
fn psi_boxes<'a>(
    theta1: Iv,
    psi_ranges: &'a [Iv],
    domain: Option<&'a [Iv]>,
) -> impl Iterator<Item = Box2> + 'a {
    use std::f64::consts::TAU;
    let overlaps = move |b: &Iv| {
        domain.is_none_or(|intervals| {
            intervals.iter().any(|iv| {
                [-TAU, 0.0, TAU]
                    .iter()
                    .any(|&k| b.lo <= iv.hi + k && iv.lo + k <= b.hi)
            })
        })
    };
    psi_ranges
        .iter()
        .filter(move |b| overlaps(b))
        .map(move |&b| [theta1, b])
}

/// Newton runs with ε-inflation per offset class in the 2-D search of a θ1 window.
const WINDOW_REGION_TRIES: usize = 0;

/// Boxes the 2-D search of one θ1 window may spend (both offset classes together).
const WINDOW_BOXES: usize = 400;

/// The roots `(θ1, ψ, σ)` of the reduced system (chart 1, both offset classes `σ`) with θ1
/// in `w`, a window the θ1 polynomial could not resolve: the interval subdivision restricted
/// to `w` × the ψ domain of its shoulder ([`psi_domain`]). Chart 1 is regular on the whole
/// window when `C = e⊥·ŷ` has no zero there (`N = |ẑ_F + ŷ| ≥ |e⊥·(ẑ_F + ŷ)| = |C|`, as
/// `e⊥·ẑ_F = 0`), so no root is left to chart 2. `None` when `C` may vanish on `w` or the
/// search is not a proof.
fn window_roots(
    setup: &Setup<'_>,
    [l1, l2, l3]: [f64; 3],
    w: &articulated_poly::Window,
    stats: &mut CompleteSolve,
) -> Option<Vec<(f64, f64, f64)>> {
    let t = Iv::new(w.lo, w.hi);
    let c = t.cos().scale(setup.y.y).sub(t.sin().scale(setup.y.x));
    if c.contains_zero() {
        return None;
    }
    let (c1, s1) = (t.cos(), t.sin());
    let a_ = c1.scale(setup.p.y).sub(s1.scale(setup.p.x));
    // σ = sign(k) = sign(A/C) wherever A keeps its sign on the window.
    let sigmas: &[f64] = if a_.contains_zero() {
        &[1.0, -1.0]
    } else if (a_.lo > 0.0) == (c.lo > 0.0) {
        &[1.0]
    } else {
        &[-1.0]
    };
    let boxes: Vec<Box2> = match psi_from_equation_one(setup, t, a_, c) {
        Some(intervals) => intervals.into_iter().map(|b| [t, b]).collect(),
        None => {
            let rho = setup.p.x.hypot(setup.p.y);
            let domain = w
                .shoulder
                .and_then(|s| psi_domain(&setup.p, rho, setup.l, [l1, l2, l3], s, 0));
            psi_boxes(t, &psi_grid(), domain.as_deref()).collect()
        }
    };
    let mut budget = WINDOW_BOXES;
    let mut out = Vec::new();
    for &sigma in sigmas {
        let art = Art {
            p: [setup.p.x, setup.p.y, setup.p.z],
            y: [setup.y.x, setup.y.y, setup.y.z],
            sl: sigma * setup.l,
            l1,
            l2,
            l3,
            n_min: 0.0,
            skip: 0,
        };
        let (roots, ok) = subdivide(&art, boxes.clone(), &mut budget, WINDOW_REGION_TRIES, stats);
        if !ok {
            return None;
        }
        // The ε-inflation of the search may certify roots outside the window (Newton from
        // a box centre converges anywhere): those are the polynomial's, not the window's.
        let inside = |t1: f64| (t1 - w.lo).rem_euclid(std::f64::consts::TAU) <= w.hi - w.lo;
        for r in roots.into_iter().filter(|r| inside(r.x)) {
            let same = |d: &(f64, f64, f64)| {
                d.2 == sigma
                    && crate::ik::types::wrap_angle(d.0 - r.x).abs() < 1e-9
                    && crate::ik::types::wrap_angle(d.1 - r.y).abs() < 1e-9
            };
            if !out.iter().any(same) {
                out.push((r.x, r.y, sigma));
            }
        }
    }
    Some(out)
}

/// The ψ intervals (unwrapped, at most two) where equation (I) of
/// [`crate::ik::articulated_poly`] can hold for some θ1 in `t`: `2A²(B cψ + y_z sψ) =
/// L²C² − 2A²`, i.e. `cos(ψ − φ) = R = (L²C² − 2A²)/(2A² |(B, y_z)|)` with `φ = atan2(y_z, B)`
/// (every root of the reduced system with `C ≠ 0` satisfies it, both offset classes).
/// `a_`, `c`: enclosures of `A = e⊥·P` and `C = e⊥·ŷ` on `t`. Empty when `R` misses
/// `[−1, 1]`; `None` (no restriction) where `A` or `|(B, y_z)|` may vanish.
fn psi_from_equation_one(setup: &Setup<'_>, t: Iv, a_: Iv, c: Iv) -> Option<Vec<Iv>> {
    use std::f64::consts::PI;
    let (yx, yy, yz) = (setup.y.x, setup.y.y, setup.y.z);
    let b_ = t.cos().scale(yx).add(t.sin().scale(yy));
    let aa = a_.sqr();
    let rb = b_.sqr().add_c(yz * yz).sqrt();
    if aa.lo <= 0.0 || rb.lo <= 0.0 {
        return None;
    }
    let l2 = setup.l * setup.l;
    let r = c
        .sqr()
        .scale(l2)
        .sub(aa.scale(2.0))
        .div(aa.scale(2.0).mul(rb));
    if !r.is_finite() {
        return None;
    }
    if r.lo > 1.0 || r.hi < -1.0 {
        return Some(Vec::new());
    }
    // acos is decreasing; libm's acos is within an ulp, and the margin covers it.
    const MARGIN: f64 = 1e-10;
    let alpha = (
        r.hi.min(1.0).acos() - MARGIN,
        r.lo.max(-1.0).acos() + MARGIN,
    );
    // φ = atan2(y_z, B) is monotone in B for fixed y_z: its range is between the ends'
    // values (measured from the midpoint's, so that the cut at ±π does not matter).
    let phi = yz.atan2(b_.mid());
    let dev = |b: f64| crate::ik::types::wrap_angle(yz.atan2(b) - phi).abs();
    let d = dev(b_.lo).max(dev(b_.hi)) + MARGIN;
    if d + alpha.1 >= PI {
        return None;
    }
    if alpha.0 - d <= 0.0 {
        return Some(vec![Iv::new(phi - d - alpha.1, phi + d + alpha.1)]);
    }
    Some(vec![
        Iv::new(phi - d - alpha.1, phi + d - alpha.0),
        Iv::new(phi - d + alpha.0, phi + d + alpha.1),
    ])
}

/// `[lo, hi)` split into `n` equal boxes' intervals.
fn split_range(lo: f64, hi: f64, n: usize) -> Vec<Iv> {
    let step = (hi - lo) / n as f64;
    (0..n)
        .map(|i| Iv::new(lo + step * i as f64, lo + step * (i + 1) as f64))
        .collect()
}

/// Intervals of `ψ = θ2 + θ3` holding every solution on shoulder `shoulder` (0: `θ1` near the
/// azimuth of `P`, 1: opposite) whose elbow is not in `skip`, for the `{H}` origin `p` (frame
/// 0, `rho` its distance from the first axis), offset `l` and links `[L1, L2, L3]`; `None`
/// for "no restriction" (the whole circle).
///
/// Why it holds: every solution has `|W − P| = L`, so its planar arm point
/// `(K3, z) = (±|W_h| − L1, W_z)` is within `L` of `(K3₀, z₀) = (±ρ − L1, P_z)`
/// (`||W_h| − ρ| ≤ |W_h − P_h|`): its distance `D` from the shoulder lies in `[D₀ − L, D₀ + L]`
/// and `β = atan2(z, K3)` within `asin(L/D₀)` of `β₀` (when `D₀ > L`). Then
/// `ψ = β ± acos(M/D)` with `M/D = (D² + L3² − L2²)/(2 L3 D)`, bounded over the `D` range by
/// its values at the ends and at its critical point `sqrt(L3² − L2²)`. The intervals are
/// widened by `1e-6` plus 3.7% / 15.3% of their width at the low / high end (unevenly, so that
/// no systematic root sits on a box boundary), far above the rounding of these few
/// operations.
fn psi_domain(
    p: &Vector3<f64>,
    rho: f64,
    l: f64,
    [l1, l2, l3]: [f64; 3],
    shoulder: usize,
    skip: u8,
) -> Option<Vec<Iv>> {
    use std::f64::consts::TAU;
    let sign = if shoulder == 0 { 1.0 } else { -1.0 };
    let k0 = sign * rho - l1;
    let d0 = k0.hypot(p.z);
    if d0.is_nan() || d0 <= l * (1.0 + 1e-6) {
        return None;
    }
    let (inner, outer) = ((l2 - l3).abs(), l2 + l3);
    // Widened by far more than the rounding of `d0`: at a stretched (or folded) elbow with the
    // offset along the arm (home poses) `d0 − L` equals `L2 + L3` exactly, and a rounding
    // excess emptied the range, leaving no box and a "certified" answer without the solution.
    let margin = REACH_MARGIN * (d0 + l);
    let (d_lo, d_hi) = ((d0 - l - margin).max(inner), (d0 + l + margin).min(outer));
    let mut out: Vec<Iv> = Vec::with_capacity(2);
    if d_lo > d_hi {
        return Some(out);
    }
    let c0 = l3 * l3 - l2 * l2;
    let f = |d: f64| ((d * d + c0) / (2.0 * l3 * d)).clamp(-1.0, 1.0);
    let (mut f_lo, mut f_hi) = (f(d_lo).min(f(d_hi)), f(d_lo).max(f(d_hi)));
    if c0 > 0.0 && (d_lo..=d_hi).contains(&c0.sqrt()) {
        let v = f(c0.sqrt());
        f_lo = f_lo.min(v);
        f_hi = f_hi.max(v);
    }
    let (delta_lo, delta_hi) = (f_hi.acos(), f_lo.acos());
    let beta0 = p.z.atan2(k0);
    let beta_w = (l / d0).min(1.0).asin();
    let mut raw: Vec<(f64, f64)> = Vec::with_capacity(2);
    for elbow in 0..2 {
        if skip & (1 << (2 * shoulder + elbow)) != 0 {
            continue;
        }
        raw.push(if elbow == 0 {
            (beta0 - beta_w + delta_lo, beta0 + beta_w + delta_hi)
        } else {
            (beta0 - beta_w - delta_hi, beta0 + beta_w - delta_lo)
        });
    }
    // Merge first (the two elbows' intervals are symmetric about β₀, where the elbow's
    // near-double roots sit), then widen unevenly so that no bisection point of the
    // subdivision falls on β₀ or an interval's centre: a root on a box boundary cannot be
    // certified until the boxes are far narrower than its distance to that boundary.
    if raw.len() == 2 && raw[1].1 >= raw[0].0 - 1e-3 && raw[0].1 >= raw[1].0 - 1e-3 {
        raw = vec![(raw[0].0.min(raw[1].0), raw[0].1.max(raw[1].1))];
    }
    for (lo, hi) in raw {
        let w = hi - lo;
        let iv = Iv::new(lo - 1e-6 - 0.037_1 * w, hi + 1e-6 + 0.152_9 * w);
        if iv.width() >= TAU - 0.1 {
            return None;
        }
        out.push(iv);
    }
    Some(out)
}

/// The articulated arm: chart 1 (subdivision + Krawczyk on `(θ1, ψ)`, each offset class)
/// where `N ≥` [`chart2_n`], chart 2 ([`ArtNear`]) around the wrist singularity.
fn articulated(
    setup: &Setup<'_>,
    stats: &mut CompleteSolve,
    skip: u8,
    restrict: bool,
) -> Result<Vec<Candidate>, IkError> {
    let ArmLengths::Articulated { l1, l2, l3 } = setup.structure.arm.lengths else {
        return Err(IkError::Unsupported(
            "articulated arm without lengths".into(),
        ));
    };
    use std::f64::consts::PI;
    let mut out = Vec::new();
    let mut certified = true;
    let mut budget = MAX_BOXES;
    let p = [setup.p.x, setup.p.y, setup.p.z];
    let y = [setup.y.x, setup.y.y, setup.y.z];
    let arm_from = |t1: f64, psi: f64, w: Vector3<f64>| {
        let (s1, c1) = t1.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let k = c1 * w.x + s1 * w.y - l1;
        let t2 = (w.z - l3 * sp).atan2(k - l3 * cp);
        Candidate::isolated([t1, t2, psi - t2])
    };
    // Chart 1. θ1 can only lie where |e⊥·P| ≤ L (e⊥·W = 0 and W = P − L u): two arcs of
    // half-width asin(L/ρ) around the azimuth of P and its opposite, or the whole circle
    // when P is within L of the first axis.
    // Chart 2 proper ([`ArtNear`], P within L of the first axis) must keep away from a
    // vertical forearm (θ1 undefined by ẑ_F there): its cone around −ŷ is at most half ŷ's
    // angle from the vertical. If ŷ is then within 2e-7 rad of vertical, chart 2 is off and
    // chart 1 alone cannot prove anything below N = n_min.
    let vertical = setup.y.z.abs().min(1.0).acos();
    // With the arm plane defined everywhere on chart 2, it takes the plane from W and keeps
    // its full width ([`ArtBand`]).
    let band = band_chart_applies(setup);
    let chart2_r = if band {
        CHART2_R
    } else {
        CHART2_R.min((0.5 * vertical).tan())
    };
    let use_chart2 = chart2_r > 1e-7;
    let n_min = if use_chart2 {
        chart2_n(chart2_r) * (1.0 - 1e-9)
    } else {
        2e-7
    };
    let rho = setup.p.x.hypot(setup.p.y);
    let mut theta_ranges: Vec<Iv> = Vec::new();
    let on_arcs = rho > setup.l * (1.0 + 1e-6);
    if on_arcs {
        let alpha = setup.p.y.atan2(setup.p.x);
        let beta = (setup.l / rho).min(1.0).asin() + 1e-9;
        // Widened unevenly: a root at the arc's centre (u in the arm plane, common at
        // degenerate wrist angles) must not land on a bisection boundary, where Krawczyk
        // cannot certify it.
        let (lo, hi) = (1.037_1 * beta, 1.052_9 * beta);
        theta_ranges.push(Iv::new(alpha - lo, alpha + hi));
        theta_ranges.push(Iv::new(alpha + PI - lo, alpha + PI + hi));
    } else {
        theta_ranges = split_range(-PI + SHIFT[0], PI + SHIFT[0], THETA_GRID);
    }
    let psi_ranges = psi_grid();
    // Chart 1's initial boxes: each θ1 arc (shoulder 0 around the azimuth of P, shoulder 1
    // opposite) with only the ψ intervals its reachable, not-skipped elbows can take
    // ([`psi_domain`]), or the whole ψ circle.
    let mut boxes1: Vec<Box2> = Vec::new();
    for (k, &a) in theta_ranges.iter().enumerate() {
        let domain = if restrict && on_arcs {
            psi_domain(&setup.p, rho, setup.l, [l1, l2, l3], k, skip)
        } else {
            None
        };
        boxes1.extend(psi_boxes(a, &psi_ranges, domain.as_deref()));
    }
    // If N = |ẑ_F + ŷ| exceeds chart 1's threshold on every initial box, no solution lies
    // near the wrist singularity: chart 1 hands nothing over and chart 2 is not needed.
    let chart2_needed = !restrict
        || boxes1.iter().any(|b| {
            let probe = Art {
                p,
                y,
                sl: setup.l,
                l1,
                l2,
                l3,
                n_min,
                skip: 0,
            };
            probe.residual(b[0], b[1]).1.lo <= n_min
        });
    for sigma in [1.0, -1.0] {
        let art = Art {
            p,
            y,
            sl: sigma * setup.l,
            l1,
            l2,
            l3,
            n_min,
            skip,
        };
        let boxes = boxes1.clone();
        let excluded_before = stats.excluded_by_n;
        let (roots, ok) = subdivide(&art, boxes, &mut budget, MAX_REGION_TRIES, stats);
        if !use_chart2 && stats.excluded_by_n > excluded_before {
            certified = false;
        }
        certified &= ok;
        let mut distinct: Vec<Vector2<f64>> = Vec::new();
        for r in roots {
            let same = |d: &Vector2<f64>| {
                crate::ik::types::wrap_angle(d.x - r.x).abs() < 1e-9
                    && crate::ik::types::wrap_angle(d.y - r.y).abs() < 1e-9
            };
            if !distinct.iter().any(same) {
                distinct.push(r);
            }
        }
        for r in distinct {
            stats.reduced_roots += 1;
            let (t1, psi) = (r.x, r.y);
            let (s1, c1) = t1.sin_cos();
            let (sp, cp) = psi.sin_cos();
            let z = Vector3::new(c1 * cp, s1 * cp, sp);
            let nz = (z + setup.y).norm();
            if nz == 0.0 {
                stats.singular_skipped += 1;
                continue;
            }
            let w = setup.p - (z + setup.y) * (sigma * setup.l / nz);
            out.push(arm_from(t1, psi, w));
        }
    }
    // Chart 2 around ẑ_F = −ŷ, slightly wider than chart 1's exclusion so that every point
    // chart 1 discards is strictly inside it.
    let yv = setup.y;
    let helper = if yv.x.abs() < 0.6 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let ea = yv.cross(&helper).normalize();
    let eb = yv.cross(&ea);
    if !use_chart2 {
        // ŷ vertical: chart 2 is off, and the τ = 0 family (ẑ_F = −ŷ, a vertical forearm,
        // which chart 1 cannot reach) is solved explicitly instead, so that its solutions
        // are returned (the answer stays uncertified: chart 1 proves nothing for N < 2e-7).
        out.extend(vertical_forearm_candidates(setup, [l1, l2, l3]));
    }
    if !use_chart2 || !chart2_needed {
        stats.certified &= certified;
        out.extend(capped_near_vertical(setup, [l1, l2, l3], stats));
        return Ok(out);
    }
    // Uneven in r for the same reason: the τ = 0 roots are at r = 0 exactly.
    let phi0 = 0.345_678_912;
    let r_ranges = split_range(-1.037_1 * chart2_r, 1.052_9 * chart2_r, 2);
    let phi_ranges = split_range(phi0 - 0.05, phi0 + PI + 0.05, 4);
    for label in [1.0, -1.0] {
        for eta in [1.0, -1.0] {
            let near = ArtNear {
                p,
                y,
                ea: [ea.x, ea.y, ea.z],
                eb: [eb.x, eb.y, eb.z],
                sl: label * setup.l,
                eta,
                l1,
                l2,
                l3,
                skip,
            };
            let boxes = r_ranges
                .iter()
                .flat_map(|&a| phi_ranges.iter().map(move |&b| [a, b]))
                .collect();
            certified &= if band {
                chart2_candidates(
                    &ArtBand(near),
                    boxes,
                    &mut budget,
                    stats,
                    &arm_from,
                    &mut out,
                )
            } else {
                chart2_candidates(&near, boxes, &mut budget, stats, &arm_from, &mut out)
            };
        }
    }
    stats.certified &= certified;
    out.extend(capped_near_vertical(setup, [l1, l2, l3], stats));
    Ok(out)
}

/// A chart of the wrist-singularity neighbourhood ([`ArtNear`], [`ArtBand`]): the arm at a
/// root.
trait Chart2: Chart {
    /// `(θ1, ψ, W)` in reference variables at the root `x`; `None` where θ1 is undefined.
    fn arm_at(&self, x: Vector2<f64>) -> Option<(f64, f64, Vector3<f64>)>;
}

impl Chart2 for ArtNear {
    fn arm_at(&self, x: Vector2<f64>) -> Option<(f64, f64, Vector3<f64>)> {
        let (z, w) = self.geometry(x.x, x.y);
        let zh = z[0].hypot(z[1]);
        if zh == 0.0 {
            return None;
        }
        let t1 = (self.eta * z[1]).atan2(self.eta * z[0]);
        let psi = z[2].atan2(self.eta * zh);
        Some((t1, psi, Vector3::new(w[0], w[1], w[2])))
    }
}

impl Chart2 for ArtBand {
    /// `None` if the forearm origin is on the first axis.
    fn arm_at(&self, x: Vector2<f64>) -> Option<(f64, f64, Vector3<f64>)> {
        let eta = self.0.eta;
        let (z, w) = self.0.geometry(x.x, x.y);
        let wh = w[0].hypot(w[1]);
        if wh == 0.0 {
            return None;
        }
        let cp = eta * (z[0] * w[0] + z[1] * w[1]) / wh;
        let t1 = (eta * w[1]).atan2(eta * w[0]);
        Some((t1, z[2].atan2(cp), Vector3::new(w[0], w[1], w[2])))
    }
}

/// Subdivides one chart-2 chart from `boxes` and appends the arm candidate of each distinct
/// root to `out` (a root where θ1 is undefined counted as skipped); whether every box was
/// decided.
fn chart2_candidates<C: Chart2>(
    chart: &C,
    boxes: Vec<Box2>,
    budget: &mut usize,
    stats: &mut CompleteSolve,
    arm_from: &dyn Fn(f64, f64, Vector3<f64>) -> Candidate,
    out: &mut Vec<Candidate>,
) -> bool {
    let (roots, ok) = subdivide(chart, boxes, budget, MAX_REGION_TRIES, stats);
    let mut distinct: Vec<Vector2<f64>> = Vec::new();
    for r in roots {
        if !distinct.iter().any(|d| (d - r).amax() < 1e-9) {
            distinct.push(r);
        }
    }
    for r in distinct {
        stats.reduced_roots += 1;
        match chart.arm_at(r) {
            Some((t1, psi, w)) => out.push(arm_from(t1, psi, w)),
            None => stats.singular_skipped += 1,
        }
    }
    ok
}

/// `ŷ` within this distance of the vertical (`|ŷ_h|`) has its vertical-ŷ candidates added
/// to a subdivision that hit its cap ([`capped_near_vertical`]).
pub const NEAR_VERTICAL_Y: f64 = 1e-3;

/// Where the subdivision hit its box cap (not certified) with `ŷ` within
/// [`NEAR_VERTICAL_Y`] of the vertical — the boxes pile up against the vertical forearm
/// there — the candidates of the exactly vertical pose ([`vertical_roots`],
/// [`vertical_forearm_family`]): the solutions move by about `L·tilt/N` from them, within
/// reach of the polish in [`finish`], so the uncertified answer still holds them (before the
/// band chart, at a tilt of 1e-6 rad, 74 of 5,376 solutions on 400 random positions were
/// missing without them; with it the cap is no longer hit on those positions).
fn capped_near_vertical(
    setup: &Setup<'_>,
    lengths: [f64; 3],
    stats: &CompleteSolve,
) -> Vec<Candidate> {
    if !stats.capped || setup.y.x.hypot(setup.y.y) > NEAR_VERTICAL_Y {
        return Vec::new();
    }
    let mut out: Vec<Candidate> = vertical_roots(setup, lengths)
        .map(|r| r.into_iter().map(|(_, c)| c).collect())
        .unwrap_or_default();
    out.extend(vertical_forearm_family(setup, lengths).0);
    out
}

/// The arm candidates of the τ = 0 family when `ŷ` is vertical: the forearm along `−ŷ`
/// (`sψ = −ŷ_z`, `cψ = 0`), the offset `u` any horizontal unit vector, so the forearm origin
/// `W = P − L u` has `W_z = P_z` and the elbow closes when `(e·W − L1)² = L2² − (P_z −
/// L3 sψ)²`: `|W_h|` takes at most four values (both shoulders, both signs of the root), and
/// each fixes the angle of `u` from `P_h·u = (ρ² + L² − |W_h|²)/(2L)` up to its two signs.
/// Candidates only: each is polished and verified by FK in [`finish`] like every other.
fn vertical_forearm_candidates(setup: &Setup<'_>, lengths: [f64; 3]) -> Vec<Candidate> {
    vertical_forearm_family(setup, lengths).0
}

/// [`vertical_forearm_candidates`], and why the family's closed form is not a proof that it
/// has no other member, if it is not: a double value (a square root or an arc cosine at
/// the edge of its domain within 1e-9, a tangency where two members merge), or a forearm
/// origin on the first axis (θ1 free).
fn vertical_forearm_family(
    setup: &Setup<'_>,
    [l1, l2, l3]: [f64; 3],
) -> (Vec<Candidate>, Option<String>) {
    let (p, l) = (setup.p, setup.l);
    let sp = -setup.y.z.signum();
    let psi = sp * std::f64::consts::FRAC_PI_2;
    let r2 = l2 * l2 - (p.z - l3 * sp).powi(2);
    let rho = p.x.hypot(p.y);
    let mut out = Vec::new();
    let mut degenerate = None;
    if r2.abs() <= 1e-9 * l2 * l2 {
        degenerate = Some(format!(
            "the vertical-forearm family is at a tangency (its elbow closure has a double root, r² = {r2:.3e} m²)"
        ));
    }
    // A tangency within rounding (a folded or stretched elbow) still gives its candidate.
    if !((r2 >= 0.0 || degenerate.is_some()) && rho > 0.0 && l > 0.0) {
        return (out, degenerate);
    }
    let r = r2.max(0.0).sqrt();
    let alpha = p.y.atan2(p.x);
    for (eta, reach) in [(1.0, l1 + r), (1.0, l1 - r), (-1.0, l1 + r), (-1.0, l1 - r)] {
        // e·W = reach, with e = η W_h / |W_h|: |W_h| = η · reach must be positive.
        let m = eta * reach;
        if m.abs() <= 1e-12 * (l1 + l2 + l3) {
            degenerate.get_or_insert_with(|| {
                "a vertical-forearm configuration has its forearm origin on the first axis (θ1 free)"
                    .into()
            });
        }
        if m <= 0.0 {
            continue;
        }
        let c = (rho * rho + l * l - m * m) / (2.0 * l * rho);
        if (c.abs() - 1.0).abs() <= 1e-9 {
            degenerate.get_or_insert_with(|| {
                format!(
                    "two vertical-forearm configurations merge (offset direction at the edge of its range, cos = {c:.12})"
                )
            });
        }
        if c.abs() > 1.0 + 1e-9 {
            continue;
        }
        let spread = c.clamp(-1.0, 1.0).acos();
        for phi in [alpha + spread, alpha - spread] {
            let w = Vector3::new(p.x - l * phi.cos(), p.y - l * phi.sin(), p.z);
            let t1 = (eta * w.y).atan2(eta * w.x);
            let t2 = (w.z - l3 * sp).atan2(reach - l1);
            out.push(Candidate::isolated([t1, t2, psi - t2]));
        }
    }
    (out, degenerate)
}

/// `ŷ` within this distance of the vertical (`|ŷ_h|`, the sine of the angle) where the band
/// chart does not apply ([`band_chart_applies`]: `P` within `L` of the first axis and an
/// offset direction putting the forearm origin on it near the band) is solved by
/// [`articulated_vertical`] (not certified unless within [`VERTICAL_SNAP`]): about where
/// the subdivision's second chart is off there.
pub const VERTICAL_Y: f64 = 2e-7;

/// `ŷ` within this distance of the vertical (`|ŷ_h|`, four units of rounding) is vertical
/// for [`articulated_vertical`]'s certificate. Every certificate of this module is one for
/// the `{H}` origin and axes as computed in frame 0 from the commanded pose, which carry
/// rounding of this size already (a rotation built with `cos(π/2) = 6e-17` has such a
/// tilt); a larger tilt is solved as vertical but not certified.
pub const VERTICAL_SNAP: f64 = 4.0 * f64::EPSILON;

/// The articulated arm with the hand's y axis vertical ([`crate::ik::articulated_vertical`]):
/// for each shoulder the certified roots of the closure polynomial, and the vertical-forearm
/// family ([`vertical_forearm_family`]); every candidate finished (polished and FK-verified
/// on the commanded pose) like the subdivision's. Certified when `|ŷ_h| ≤`
/// [`VERTICAL_SNAP`], every root is isolated and the family is not degenerate; a `ŷ`
/// tilted by at most [`VERTICAL_Y`] where the subdivision has no second chart (see
/// [`VERTICAL_Y`]) is solved as if vertical and the answer says it is not certified.
/// `Ok(Err(reason))` when it gives up (a near-double root, `P` on the first axis, a root
/// without an FK-verified solution): the caller runs the subdivision.
fn articulated_vertical(
    setup: &Setup<'_>,
    [l1, l2, l3]: [f64; 3],
    stats: &mut CompleteSolve,
) -> Result<Result<(), String>, IkError> {
    let tilt = setup.y.x.hypot(setup.y.y);
    stats.reduction = Reduction::VerticalHand { degree: 2 };
    let wrapped = |a: f64, b: f64| crate::ik::types::wrap_angle(a - b).abs();
    // A tilted ŷ moves the solutions off the vertical ones (by about L·tilt/N in θ1): the
    // polish's own guard then.
    let same = if tilt <= VERTICAL_SNAP { 1e-6 } else { 1e-3 };
    // Whether some solution found so far has the candidate's arm joints: each root must give
    // one (it may coincide with another root's, e.g. a root of f at N = 0 is also a member
    // of the vertical-forearm family).
    let has_arm = |stats: &CompleteSolve, x: &[f64; 3]| {
        let arm = &setup.structure.arm;
        stats
            .solutions
            .iter()
            .chain(&stats.singular_continua)
            .any(|s| {
                (0..3).all(|k| {
                    let v = x[k] - arm.offsets[k];
                    let q = s.joints[arm.joints[k]];
                    if setup.robot.model().joints[arm.joints[k]].kind == JointKind::Revolute {
                        wrapped(v, q) < same
                    } else {
                        (v - q).abs() < same
                    }
                })
            })
    };
    let roots = match vertical_roots(setup, [l1, l2, l3]) {
        Ok(r) => r,
        Err(why) => return Ok(Err(why)),
    };
    for (mu, c) in &roots {
        stats.reduced_roots += 1;
        stats.certified_roots += 1;
        finish(setup, std::slice::from_ref(c), stats)?;
        if !has_arm(stats, &c.x) {
            return Ok(Err(format!(
                "the certified root μ = {mu:.12} of the vertical-ŷ closure polynomial gave no FK-verified solution"
            )));
        }
    }
    let (family, degenerate) = vertical_forearm_family(setup, [l1, l2, l3]);
    for c in &family {
        stats.reduced_roots += 1;
        finish(setup, std::slice::from_ref(c), stats)?;
        if !has_arm(stats, &c.x) {
            return Ok(Err(
                "a vertical-forearm configuration gave no FK-verified solution".into(),
            ));
        }
    }
    // θ6 = ±90° is a continuum in θ5 that only the subdivision's second chart classifies
    // (the vertical-forearm family's c5 = 0 is regular: its wrist comes from the offset).
    let WristStructure::Duj { joints, .. } = setup.structure.wrist else {
        return Ok(Err("no DUJ wrist".into()));
    };
    if !stats.singular_continua.is_empty()
        || stats
            .solutions
            .iter()
            .any(|s| s.joints[joints[2]].cos().abs() < 1e-6)
    {
        return Ok(Err(
            "a solution at (or within 1e-6 of) θ6 = ±90°, where the DUJ wrist has a continuum in θ5"
                .into(),
        ));
    }
    if let Some(why) = degenerate {
        stats.certified = false;
        stats.uncertified_reasons.push(why);
    }
    if tilt > VERTICAL_SNAP {
        stats.certified = false;
        stats.uncertified_reasons.push(format!(
            "the hand's y axis is {tilt:.1e} rad from the vertical: solved as if vertical (certified only there) and polished on the pose; solutions the tilt creates at a singular configuration are not excluded"
        ));
    }
    Ok(Ok(()))
}

/// The arm candidates of [`articulated_vertical`]'s closure roots, both shoulders, each with
/// its offset angle μ (`ŷ` taken as vertical with the sign of `ŷ_z`); `Err(reason)` when the
/// isolation gives up or `P` is on the first axis (θ1 not fixed by the pose).
fn vertical_roots(
    setup: &Setup<'_>,
    [l1, l2, l3]: [f64; 3],
) -> Result<Vec<(f64, Candidate)>, String> {
    use crate::ik::articulated_vertical::{Closure, MAX_ROOTS, isolate};
    let (p, l) = (setup.p, setup.l);
    let rho = p.x.hypot(p.y);
    if rho.is_nan() || rho <= 1e-9 * (l1 + l2 + l3) {
        return Err("ŷ vertical with P on the first axis: θ1 is not fixed by the pose".into());
    }
    let y_z = if setup.y.z < 0.0 { -1.0 } else { 1.0 };
    let phi_y = y_z * std::f64::consts::FRAC_PI_2;
    let mut out = Vec::with_capacity(2 * MAX_ROOTS);
    for eta in [1.0, -1.0] {
        let a = eta * rho - l1;
        let f = Closure::new(a, p.z, y_z, l, [l1, l2, l3]);
        let mut brackets = [(0.0, 0.0); MAX_ROOTS];
        let n = isolate(&f, &mut brackets).map_err(|why| why.to_string())?;
        let t1 = (eta * p.y).atan2(eta * p.x);
        for &(lo, hi) in &brackets[..n] {
            let mu = f.refine(lo, hi);
            let (sm, cm) = mu.sin_cos();
            let psi = 2.0 * mu - phi_y;
            let (sp, cp) = psi.sin_cos();
            // e·W − L1 = a − L cos μ, W_z = P_z − L sin μ.
            let t2 = (p.z - l * sm - l3 * sp).atan2(a - l * cm - l3 * cp);
            out.push((mu, Candidate::isolated([t1, t2, psi - t2])));
        }
    }
    Ok(out)
}

/// The articulated arm by the θ1 polynomial ([`crate::ik::articulated_poly`]): every
/// certified root becomes one candidate, finished as the subdivision's are. `Ok(Err(reason))`
/// when the polynomial path gives up (its own [`articulated_poly::GiveUp`], or a certified
/// root that yields no FK-verified solution): the caller then runs the subdivision, so an
/// answer from here is complete whenever it is returned.
fn articulated_polynomial(
    setup: &Setup<'_>,
    stats: &mut CompleteSolve,
) -> Result<Result<(), String>, IkError> {
    let ArmLengths::Articulated { l1, l2, l3 } = setup.structure.arm.lengths else {
        return Err(IkError::Unsupported(
            "articulated arm without lengths".into(),
        ));
    };
    let lengths = articulated_poly::ArticulatedLengths {
        l1,
        l2,
        l3,
        l: setup.l,
    };
    // Exactly vertical (to rounding): the vertical reduction, certified. Tilted a little:
    // the subdivision's band chart certifies where it applies ([`band_chart_applies`]);
    // elsewhere the vertical reduction's solutions, not certified.
    let tilt = setup.y.x.hypot(setup.y.y);
    if tilt <= VERTICAL_SNAP || (tilt <= VERTICAL_Y && !band_chart_applies(setup)) {
        return articulated_vertical(setup, [l1, l2, l3], stats);
    }
    let p = [setup.p.x, setup.p.y, setup.p.z];
    let y = [setup.y.x, setup.y.y, setup.y.z];
    let mut roots = [articulated_poly::ArmRoot::EMPTY; articulated_poly::MAX_ROOTS];
    let mut windows = [articulated_poly::Window::EMPTY; articulated_poly::MAX_WINDOWS];
    let isolation = match articulated_poly::roots(&p, &y, &lengths, &mut roots, &mut windows) {
        Ok(i) => i,
        Err(why) => return Ok(Err(why.to_string())),
    };
    let n = isolation.roots;
    stats.reduction = Reduction::ThetaPolynomial {
        degree: articulated_poly::H_DEGREE,
    };
    stats.reduced_roots = n;
    stats.certified_roots = n;
    stats.polynomial_windows = isolation.windows;
    let closed_form = |t1: f64, psi: f64, sigma: f64| {
        let (s1, c1) = t1.sin_cos();
        let (sp, cp) = psi.sin_cos();
        let z = Vector3::new(c1 * cp, s1 * cp, sp);
        let nz = (z + setup.y).norm();
        let w = setup.p - (z + setup.y) * (sigma * setup.l / nz);
        let reach = c1 * w.x + s1 * w.y - l1;
        let t2 = (w.z - l3 * sp).atan2(reach - l3 * cp);
        (nz > 0.0 && t2.is_finite()).then_some([t1, t2, psi - t2])
    };
    let polish = |r: &articulated_poly::ArmRoot| {
        let art = Art {
            p,
            y,
            sl: r.sigma * setup.l,
            l1,
            l2,
            l3,
            n_min: 0.0,
            skip: 0,
        };
        art.newton(Vector2::new(r.x[0], r.x[1] + r.x[2]))
            .and_then(|v| closed_form(v.x, v.y, r.sigma).map(|x| (v.x, x)))
    };
    for r in &roots[..n] {
        // Polish (θ1, ψ) on chart 1's reduced system. From the bracket's secant point
        // (`!r.refined`) the result counts only if it stays in the bracket (then it is the
        // bracket's one root of H) where the recovery is well conditioned; otherwise θ1 is
        // refined on H first, and the closed-form recovery kept if Newton does not settle.
        let quick = if r.refined || !r.recovered {
            None
        } else {
            polish(r).filter(|&(t1, _)| {
                r.in_bracket(t1) && articulated_poly::conditioned(&p, &y, &lengths, t1)
            })
        };
        let x = match quick {
            Some((_, x)) => x,
            None => {
                let r = if r.refined {
                    *r
                } else {
                    articulated_poly::refined(&p, &y, &lengths, r)
                };
                if r.recovered {
                    polish(&r).map_or(r.x, |(_, x)| x)
                } else {
                    // The closed-form recovery is ill-conditioned at this root (C or Dt near
                    // 0): its ψ and σ by Newton on chart 1 from the two ψ of equation (I); a
                    // limit whose θ1 stays in the bracket is the bracket's one root (a simple
                    // root of H has one ψ and σ).
                    let found = articulated_poly::psi_candidates(&p, &y, &lengths, r.x[0])
                        .and_then(|(sigma, psis)| {
                            psis.into_iter().find_map(|psi| {
                                polish(&articulated_poly::ArmRoot {
                                    x: [r.x[0], 0.0, psi],
                                    sigma,
                                    ..r
                                })
                                .filter(|&(t1, _)| r.in_bracket(t1))
                            })
                        });
                    match found {
                        Some((_, x)) => x,
                        None => {
                            return Ok(Err(format!(
                                "the certified root θ1 = {:.12} of the θ1 polynomial: no ψ found in 2-D where its closed-form recovery is ill-conditioned",
                                r.x[0]
                            )));
                        }
                    }
                }
            }
        };
        let before = stats.solutions.len() + stats.singular_continua.len();
        finish(setup, &[Candidate::isolated(x)], stats)?;
        if stats.solutions.len() + stats.singular_continua.len() == before {
            return Ok(Err(format!(
                "the certified root θ1 = {:.12} of the θ1 polynomial gave no new FK-verified solution",
                r.x[0]
            )));
        }
    }
    // The windows: every root of the reduced system there by the 2-D search (counted in
    // `certified_roots` by it), each finished like the polynomial's.
    for w in &windows[..isolation.windows] {
        let Some(found) = window_roots(setup, [l1, l2, l3], w, stats) else {
            return Ok(Err(format!(
                "the θ1 window [{:.9}, {:.9}] the θ1 polynomial left was not resolved in 2-D",
                w.lo, w.hi
            )));
        };
        for (t1, psi, sigma) in found {
            stats.reduced_roots += 1;
            let Some(x) = closed_form(t1, psi, sigma) else {
                return Ok(Err(format!(
                    "the root θ1 = {t1:.12} of the θ1 window has no arm in closed form"
                )));
            };
            let before = stats.solutions.len() + stats.singular_continua.len();
            finish(setup, &[Candidate::isolated(x)], stats)?;
            if stats.solutions.len() + stats.singular_continua.len() == before {
                return Ok(Err(format!(
                    "the certified root θ1 = {t1:.12} of the θ1 window gave no new FK-verified solution"
                )));
            }
        }
    }
    // Near the wrist singularity τ = c5 c6 = 0 (θ6 = ±90° is a continuum in θ5) the
    // subdivision's second chart classifies solutions and continua; this path does not.
    let WristStructure::Duj { joints, .. } = setup.structure.wrist else {
        return Ok(Err("no DUJ wrist".into()));
    };
    let near_tau0 = stats
        .solutions
        .iter()
        .any(|s| (s.joints[joints[1]].cos() * s.joints[joints[2]].cos()).abs() < 1e-6);
    if near_tau0 || stats.singular_skipped > 0 || !stats.singular_continua.is_empty() {
        return Ok(Err(
            "a solution at (or within 1e-6 of) the wrist singularity c5 c6 = 0".into(),
        ));
    }
    Ok(Ok(()))
}

// ---------------------------------------------------------------------------------------
// Public API.
// ---------------------------------------------------------------------------------------

/// Every real solution for `target` (`T_base_last`, metres) with the bookkeeping of the
/// reduction; see the module docs for the method, the guarantee and its exclusions. Prepares
/// the robot once (the robot's set-up cache, [`CompleteSolver::for_robot`]); a held
/// [`CompleteSolver`] saves the cache look-up.
///
/// An empty [`CompleteSolve::solutions`] means no real solution exists (with `certified`, a
/// proof). Errors: a bad pose ([`ValidPose::new`]); [`IkError::Unsupported`] for robots
/// without an `[ik]` section, with an arm the reduction does not cover (an offset wrist on a
/// PUMA arm), or whose forearm chain does not match the named reference geometry.
pub fn solve_all_detailed(
    robot: &dyn Kinematics,
    target: &Matrix4<f64>,
) -> Result<CompleteSolve, IkError> {
    CompleteSolver::for_robot(robot)?.solve(target)
}

impl CompleteSolver<'_> {
    /// [`solve_all_detailed`] for the prepared robot.
    pub fn solve(&self, target: &Matrix4<f64>) -> Result<CompleteSolve, IkError> {
        self.solve_except(target, [false; 4])
    }

    /// [`CompleteSolver::solve`] restricted to the articulated arm branches (index of
    /// [`crate::ik::arm`]) **not** marked in `known`: a box of the subdivision on which the
    /// shoulder sign (`e·W_h`) and the elbow sign (of `sin θ3`) are strict and name a marked
    /// branch is dropped unexamined. Use it when the solutions of the marked branches are
    /// known otherwise (e.g. [`BranchStatus::Contracting`] or [`BranchStatus::Unreachable`]
    /// of [`fast_path_certificate`]): the answer then holds every solution of the unmarked
    /// branches (with `certified`, provably), and possibly some of the marked ones (from
    /// boxes straddling a sign change). Ignored for the other arms (full solve).
    pub fn solve_except(
        &self,
        target: &Matrix4<f64>,
        known: [bool; 4],
    ) -> Result<CompleteSolve, IkError> {
        self.solve_domain(&ValidPose::new(target)?, known, true, true)
    }

    /// [`CompleteSolver::solve_except`] for a pose checked once at the boundary.
    pub(crate) fn solve_except_valid(
        &self,
        valid: &ValidPose,
        known: [bool; 4],
    ) -> Result<CompleteSolve, IkError> {
        self.solve_domain(valid, known, true, true)
    }

    /// [`CompleteSolver::solve`] over the whole articulated search domain (every θ1 arc
    /// times the whole ψ circle, both charts), without the a-priori ψ bounds of the
    /// reachable elbows ([`CompleteSolver::solve`] uses them). Slower; kept as an independent
    /// check of the restricted domain.
    pub fn solve_full_domain(&self, target: &Matrix4<f64>) -> Result<CompleteSolve, IkError> {
        self.solve_domain(&ValidPose::new(target)?, [false; 4], false, false)
    }

    /// The articulated θ1-polynomial path alone ([`crate::ik::articulated_poly`]): `Ok(Ok(_))`
    /// with a certified complete answer ([`Reduction::ThetaPolynomial`]), `Ok(Err(reason))`
    /// when it gives up (then use [`CompleteSolver::solve`], which runs the subdivision), or
    /// `Ok(Err(_))` for the other arms. Errors: a bad pose.
    pub fn solve_polynomial(
        &self,
        target: &Matrix4<f64>,
    ) -> Result<Result<CompleteSolve, String>, IkError> {
        self.solve_polynomial_valid(&ValidPose::new(target)?)
    }

    /// [`CompleteSolver::solve_polynomial`] for a pose checked once at the boundary.
    pub(crate) fn solve_polynomial_valid(
        &self,
        valid: &ValidPose,
    ) -> Result<Result<CompleteSolve, String>, IkError> {
        let target = &valid.matrix();
        if self.l == 0.0 || self.structure.arm.solver != ArmSolver::Articulated {
            return Ok(Err("not an articulated arm with an offset DUJ wrist".into()));
        }
        let setup = self.setup(target);
        let mut stats = CompleteSolve::empty(Reduction::Subdivision);
        Ok(match articulated_polynomial(&setup, &mut stats)? {
            Ok(()) => {
                sort_lexicographic(&mut stats.solutions);
                Ok(stats)
            }
            Err(reason) => Err(reason),
        })
    }

    /// Today's articulated method alone: [`CompleteSolver::solve`] with the interval
    /// subdivision (restricted domain) and never the θ1 polynomial. Kept as an independent
    /// reference for the polynomial path (the tests compare the two); the other arms as
    /// [`CompleteSolver::solve`].
    pub fn solve_subdivision(&self, target: &Matrix4<f64>) -> Result<CompleteSolve, IkError> {
        self.solve_domain(&ValidPose::new(target)?, [false; 4], true, false)
    }

    fn solve_domain(
        &self,
        valid: &ValidPose,
        known: [bool; 4],
        restrict: bool,
        polynomial_first: bool,
    ) -> Result<CompleteSolve, IkError> {
        let target = &valid.matrix();
        let skip = known
            .iter()
            .enumerate()
            .fold(0u8, |m, (b, &k)| if k { m | (1 << b) } else { m });
        let robot = self.robot;
        let setup = self.setup(target);
        let mut stats = CompleteSolve::empty(Reduction::Decoupled);
        if setup.l == 0.0 {
            // Decoupled: the closed form is complete (every arm branch × every wrist solution).
            match closed_form::decoupled_valid(robot, valid) {
                Ok(mut v) => {
                    stats.reduced_roots = v.len();
                    sort_lexicographic(&mut v);
                    stats.solutions = v;
                }
                Err(IkError::Unreachable { .. }) => {}
                Err(e) => return Err(e),
            }
            return Ok(stats);
        }
        let candidates = match setup.structure.arm.solver {
            ArmSolver::Cartesian | ArmSolver::Cylindrical2 => {
                stats.reduction = Reduction::Explicit;
                explicit(&setup, &mut stats)
            }
            ArmSolver::Cylindrical1 | ArmSolver::Spherical => {
                let (c, degree) = polynomial(&setup, &mut stats);
                stats.reduction = Reduction::Polynomial { degree };
                c
            }
            ArmSolver::Articulated => {
                if polynomial_first {
                    let mut poly = stats.clone();
                    match articulated_polynomial(&setup, &mut poly)? {
                        Ok(()) => {
                            sort_lexicographic(&mut poly.solutions);
                            return Ok(poly);
                        }
                        Err(reason) => stats.polynomial_gave_up = Some(reason),
                    }
                }
                stats.reduction = Reduction::Subdivision;
                articulated(&setup, &mut stats, skip, restrict)?
            }
            ArmSolver::Puma => {
                return Err(IkError::Unsupported(format!(
                    "complete solver: no reduction for an offset DUJ wrist on the PUMA arm of `{}`",
                    robot.name()
                )));
            }
        };
        finish(&setup, &candidates, &mut stats)?;
        sort_lexicographic(&mut stats.solutions);
        Ok(stats)
    }

    /// [`solve_all`] for the prepared robot.
    pub fn solve_all(&self, target: &Matrix4<f64>) -> Result<Vec<Solution>, IkError> {
        self.solve(target)?.into_result()
    }
}

/// Every real isolated solution for `target` (`T_base_last`, metres), verified by FK,
/// distinct, sorted lexicographically (see [`solve_all_detailed`] and the module docs).
///
/// Errors: as [`solve_all_detailed`]; [`IkError::Singular`] if a singular continuum of
/// solutions reaches the pose ([`CompleteSolve::into_result`]); [`IkError::Unreachable`] if
/// there is no real solution.
pub fn solve_all(robot: &dyn Kinematics, target: &Matrix4<f64>) -> Result<Vec<Solution>, IkError> {
    solve_all_detailed(robot, target)?.into_result()
}

// ---------------------------------------------------------------------------------------
// Fast-path certificate.
// ---------------------------------------------------------------------------------------

/// What [`fast_path_certificate`] proved about one arm branch (the branch indices of
/// [`crate::ik::arm`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BranchStatus {
    /// The branch is regular on the whole ball `|W − P| ≤ L` and its fixed-point map is a
    /// contraction with Lipschitz bound `kappa < 1`: exactly one solution per offset class
    /// (× the two wrist twins), and the iteration converges to it from the zero-offset guess.
    Contracting {
        /// Upper bound on the Lipschitz constant of `W ↦ P − σ L n(ẑ_F(arm_b(W)))`.
        kappa: f64,
    },
    /// No configuration of this branch reaches any point of the ball: no solutions.
    Unreachable,
    /// Neither could be shown (near an arm singularity, the workspace boundary, the first
    /// axis or the wrist singularity): use the complete solver.
    Inconclusive,
}

/// A cheap sufficient condition under which the paper's iterative method (bisector form, one
/// run per arm branch and offset class from the zero-offset guess) finds **every** real
/// solution; see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct FastPathCertificate {
    /// Whether the condition holds (every branch contracting or unreachable).
    pub holds: bool,
    /// The exact number of real solutions when `holds` (4 per contracting branch); `None` if
    /// the certificate does not hold or the wrist decouples (zero offset: the closed form is
    /// complete and its count is whatever it returns).
    pub solutions: Option<usize>,
    /// Per arm branch, in branch order.
    pub branches: Vec<BranchStatus>,
    /// Why it holds or fails, with numbers.
    pub reason: String,
}

/// Tests the contraction certificate for `target` (`T_base_last`, metres): a few dozen flops,
/// no FK, once the robot is prepared (this free function prepares it on every call; hold a
/// [`CompleteSolver`] to skip that). When it holds, every solution is the unique fixed point of one (arm branch,
/// offset class) pair, so a driver may return the iterative method's solutions as complete
/// after checking it found [`FastPathCertificate::solutions`] of them.
///
/// Errors: a bad pose; [`IkError::Unsupported`] as [`solve_all_detailed`].
pub fn fast_path_certificate(
    robot: &dyn Kinematics,
    target: &Matrix4<f64>,
) -> Result<FastPathCertificate, IkError> {
    CompleteSolver::for_robot(robot)?.certificate(target)
}

impl CompleteSolver<'_> {
    /// [`fast_path_certificate`] for the prepared robot (about 0.1 µs: no FK, no set-up).
    pub fn certificate(&self, target: &Matrix4<f64>) -> Result<FastPathCertificate, IkError> {
        self.certificate_valid(&ValidPose::new(target)?)
    }

    /// [`CompleteSolver::certificate`] for a pose checked once at the boundary.
    pub(crate) fn certificate_valid(
        &self,
        valid: &ValidPose,
    ) -> Result<FastPathCertificate, IkError> {
        let target = &valid.matrix();
        let robot = self.robot;
        let setup = self.setup(target);
        let (p, y, l) = (setup.p, setup.y, setup.l);
        if l == 0.0 {
            return Ok(FastPathCertificate {
            holds: true,
            solutions: None,
            branches: Vec::new(),
            reason:
                "zero wrist offset: position and orientation decouple, the closed form is complete"
                    .into(),
        });
        }
        let rho = p.x.hypot(p.y);
        let rho_min = rho - l;
        // Lipschitz bound of n∘ẑ_F over the ball, given ẑ_F at P and the bound on ẑ_F's own
        // Lipschitz constant; None if the wrist singularity may be inside.
        let kappa = |z0: Vector3<f64>, lip_z: f64| {
            let n_min = (z0 + y).norm() - l * lip_z;
            (n_min > 2.0 * MIN_C5C6).then(|| l * lip_z / n_min)
        };
        let status = |k: Option<f64>| match k {
            Some(kappa) if kappa < 1.0 => BranchStatus::Contracting { kappa },
            _ => BranchStatus::Inconclusive,
        };
        let arm = &setup.structure.arm;
        let mut reason = String::new();
        let branches = match arm.solver {
            ArmSolver::Cartesian => vec![status(kappa(Vector3::z(), 0.0))],
            ArmSolver::Cylindrical2 => {
                if rho_min > 0.0 {
                    vec![status(kappa(Vector3::z(), 0.0))]
                } else {
                    reason = format!("wrist centre within L of the first axis (ρ = {rho:.4} m)");
                    vec![BranchStatus::Inconclusive]
                }
            }
            ArmSolver::Cylindrical1 => {
                if rho_min > 0.0 {
                    let z0 = Vector3::new(p.x / rho, p.y / rho, 0.0);
                    vec![status(kappa(z0, 1.0 / rho_min))]
                } else {
                    reason = format!("wrist centre within L of the first axis (ρ = {rho:.4} m)");
                    vec![BranchStatus::Inconclusive]
                }
            }
            ArmSolver::Spherical => {
                let r = p.norm();
                if rho_min > 0.0 && r > l {
                    let s = status(kappa(p / r, 1.0 / (r - l)));
                    vec![s, s]
                } else {
                    reason = format!("wrist centre within L of the first axis (ρ = {rho:.4} m)");
                    vec![BranchStatus::Inconclusive; 2]
                }
            }
            ArmSolver::Articulated => {
                let ArmLengths::Articulated { l1, l2, l3 } = arm.lengths else {
                    return Err(IkError::Unsupported(
                        "articulated arm without lengths".into(),
                    ));
                };
                let (statuses, failed) = articulated_statuses(&p, &y, l, [l1, l2, l3]);
                if let Some(f) = failed {
                    reason = format!(
                        "shoulder branch {}: the ball |W − P| ≤ L meets an arm singularity (ρ = {rho:.4} m, reach {:.4} m in [{}, {}])",
                        f.shoulder, f.reach, f.inner, f.outer
                    );
                }
                statuses.to_vec()
            }
            ArmSolver::Puma => {
                return Err(IkError::Unsupported(format!(
                    "fast-path certificate: no reduction for an offset DUJ wrist on the PUMA arm of `{}`",
                    robot.name()
                )));
            }
        };
        let holds = branches
            .iter()
            .all(|b| !matches!(b, BranchStatus::Inconclusive));
        let contracting = branches
            .iter()
            .filter(|b| matches!(b, BranchStatus::Contracting { .. }))
            .count();
        let worst = branches
            .iter()
            .filter_map(|b| match b {
                BranchStatus::Contracting { kappa } => Some(*kappa),
                _ => None,
            })
            .fold(0.0, f64::max);
        if holds {
            reason = format!(
                "{contracting} contracting branch(es), largest Lipschitz bound {worst:.3}; the rest unreachable"
            );
        } else if reason.is_empty() {
            reason = "a branch's fixed-point map is not provably contracting (Lipschitz bound >= 1 or the wrist singularity may be inside the ball)".into();
        }
        Ok(FastPathCertificate {
            holds,
            solutions: holds.then_some(4 * contracting),
            branches,
            reason,
        })
    }
}

/// The first articulated shoulder branch whose ball meets an arm singularity (for the
/// certificate's report).
struct ArticulatedFailure {
    shoulder: usize,
    reach: f64,
    inner: f64,
    outer: f64,
}

/// The fast-path certificate of the articulated arm (see [`fast_path_certificate`]) for the
/// `{H}` origin `p` and y axis `y` in frame 0, offset `l` and link lengths `[L1, L2, L3]`
/// (metres): the status of the four arm branches, without allocating.
fn articulated_statuses(
    p: &Vector3<f64>,
    y: &Vector3<f64>,
    l: f64,
    [l1, l2, l3]: [f64; 3],
) -> ([BranchStatus; 4], Option<ArticulatedFailure>) {
    let rho = p.x.hypot(p.y);
    let rho_min = rho - l;
    let mut out = [BranchStatus::Inconclusive; 4];
    let mut failed = None;
    for (si, shoulder) in [1.0, -1.0].into_iter().enumerate() {
        let k3 = shoulder * rho - l1;
        let d0 = k3.hypot(p.z);
        // Widened as in [`psi_domain`]: a branch whose reach the ball touches within rounding
        // (a stretched elbow at a home pose) is not unreachable.
        let margin = REACH_MARGIN * (d0 + l);
        let (d_lo, d_hi) = (d0 - l - margin, d0 + l + margin);
        let (inner, outer) = ((l2 - l3).abs(), l2 + l3);
        if d_lo > outer || d_hi < inner {
            out[2 * si] = BranchStatus::Unreachable;
            out[2 * si + 1] = BranchStatus::Unreachable;
            continue;
        }
        if !(rho_min > 0.0 && d_lo > inner && d_hi < outer) {
            if failed.is_none() {
                failed = Some(ArticulatedFailure {
                    shoulder: si,
                    reach: d0,
                    inner,
                    outer,
                });
            }
            continue;
        }
        let cos_g = |d: f64| (d * d - l2 * l2 - l3 * l3) / (2.0 * l2 * l3);
        let max_cos2 = cos_g(d_lo).powi(2).max(cos_g(d_hi).powi(2));
        let sin_min = (1.0 - max_cos2).max(0.0).sqrt();
        // Lipschitz bound of W ↦ ẑ_F on the ball. With e = (c1, s1, 0), e⊥ = (−s1, c1, 0):
        // dθ1 = e⊥·dW / ρ and dψ depends only on the in-plane part (e·dW, dW_z), with
        // |dψ| ≤ |(e·dW, dW_z)| / (L3 |sin θ3|) (the planar two-link inverse Jacobian,
        // det = L2 L3 sin θ3). ∂ẑ_F/∂θ1 = cψ e⊥ and ∂ẑ_F/∂ψ (unit, in the arm plane) are
        // orthogonal, and so are the two parts of dW, hence
        // |dẑ_F|² = cψ² dθ1² + dψ² ≤ cψ² (e⊥·dW)²/ρ² + |(e·dW, dW_z)|²/(L3 sin θ3)²
        //        ≤ max(|cψ|/ρ, 1/(L3 sin θ3))² |dW|²,
        // with |cψ| bounded on the ball from its centre value: along a segment from P,
        // |d cψ| ≤ |dψ| ≤ |dW| / (L3 sin θ3), and |W − P| ≤ L.
        let lip_psi = 1.0 / (l3 * sin_min);
        // θ1 = atan2(P_Y, P_X) (+ π): (c1, s1) = shoulder · P_h / ρ.
        let (c1, s1) = (shoulder * p.x / rho, shoulder * p.y / rho);
        let k = c1 * p.x + s1 * p.y - l1;
        let m = (k * k + p.z * p.z + l3 * l3 - l2 * l2) / (2.0 * l3);
        let base = p.z.atan2(k);
        let delta = (m / k.hypot(p.z)).clamp(-1.0, 1.0).acos();
        for (ei, psi) in [base + delta, base - delta].into_iter().enumerate() {
            let (sp, cp) = psi.sin_cos();
            let c_max = (cp.abs() + l * lip_psi).min(1.0);
            let lip_z = (c_max / rho_min).max(lip_psi);
            let z0 = Vector3::new(c1 * cp, s1 * cp, sp);
            let n_min = (z0 + y).norm() - l * lip_z;
            out[2 * si + ei] = if n_min > 2.0 * MIN_C5C6 && l * lip_z / n_min < 1.0 {
                BranchStatus::Contracting {
                    kappa: l * lip_z / n_min,
                }
            } else {
                BranchStatus::Inconclusive
            };
        }
    }
    (out, failed)
}

impl CompleteSolver<'_> {
    /// The articulated fast-path certificate's branch statuses without its report (no
    /// allocation): `None` if the robot's arm is not articulated or the wrist has no offset.
    /// Errors: a bad pose.
    pub fn articulated_certificate(
        &self,
        target: &Matrix4<f64>,
    ) -> Result<Option<[BranchStatus; 4]>, IkError> {
        self.articulated_certificate_valid(&ValidPose::new(target)?)
    }

    /// [`CompleteSolver::articulated_certificate`] for a pose checked once at the boundary.
    pub(crate) fn articulated_certificate_valid(
        &self,
        valid: &ValidPose,
    ) -> Result<Option<[BranchStatus; 4]>, IkError> {
        let target = &valid.matrix();
        let ArmLengths::Articulated { l1, l2, l3 } = self.structure.arm.lengths else {
            return Ok(None);
        };
        if self.l == 0.0 || self.structure.arm.solver != ArmSolver::Articulated {
            return Ok(None);
        }
        let setup = self.setup(target);
        Ok(Some(
            articulated_statuses(&setup.p, &setup.y, setup.l, [l1, l2, l3]).0,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interval_operations_enclose_point_results() {
        let mut seed = 1u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 8.0 - 4.0
        };
        for _ in 0..2000 {
            let (a, b, c, d) = (next(), next(), next(), next());
            let x = Iv::new(a.min(b), a.max(b));
            let y = Iv::new(c.min(d), c.max(d));
            for t in [0.0, 0.3, 0.7, 1.0] {
                let px = x.lo + t * (x.hi - x.lo);
                let py = y.hi - t * (y.hi - y.lo);
                let inside = |i: Iv, v: f64| i.lo <= v && v <= i.hi;
                assert!(inside(x.add(y), px + py));
                assert!(inside(x.sub(y), px - py));
                assert!(inside(x.mul(y), px * py));
                if !y.contains_zero() {
                    assert!(inside(x.div(y), px / py));
                }
                assert!(inside(x.sqr(), px * px));
                assert!(inside(x.sin(), px.sin()), "sin {x:?} at {px}");
                assert!(inside(x.cos(), px.cos()), "cos {x:?} at {px}");
                if px >= 0.0 {
                    assert!(inside(x.sqrt(), px.sqrt()));
                }
            }
        }
        // Extrema inside the interval.
        assert_eq!(Iv::new(1.0, 2.0).sin().hi, 1.0);
        assert_eq!(Iv::new(3.0, 3.3).cos().lo, -1.0);
        assert_eq!(Iv::new(-0.1, 0.1).cos().hi, 1.0);
    }

    /// The 2-D search of a θ1 window ([`window_roots`]) against the 1-D isolation of the θ1
    /// polynomial (an independent method): on windows around each of its roots (uneven, so
    /// that no root is centred) and between them, the window search returns exactly the
    /// polynomial's roots inside, with the same ψ and offset class; and the ψ intervals of
    /// equation (I) hold the ψ of every root.
    #[test]
    fn window_search_finds_exactly_the_polynomials_roots_in_the_window() {
        use crate::ik::types::wrap_angle;
        use std::f64::consts::{PI, TAU};
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../robots/toml/articulated-duj.toml"
        );
        let robot = crate::interpreter::DhRobot::from_path(std::path::Path::new(path)).unwrap();
        let solver = CompleteSolver::new(&robot).unwrap();
        let ArmLengths::Articulated { l1, l2, l3 } = solver.structure.arm.lengths else {
            panic!("articulated lengths");
        };
        let mut rng = crate::ik::numeric::SplitMix64::new(11);
        let mut next = || rng.next_f64();
        let (mut windows_tried, mut roots_seen) = (0, 0);
        for _ in 0..30 {
            let q: Vec<f64> = (0..6).map(|_| (2.0 * next() - 1.0) * PI).collect();
            let target = robot.fk(&q).unwrap();
            let setup = solver.setup(&target);
            let p = [setup.p.x, setup.p.y, setup.p.z];
            let y = [setup.y.x, setup.y.y, setup.y.z];
            let lengths = articulated_poly::ArticulatedLengths {
                l1,
                l2,
                l3,
                l: setup.l,
            };
            let mut found = [articulated_poly::ArmRoot::EMPTY; articulated_poly::MAX_ROOTS];
            let mut none = [articulated_poly::Window::EMPTY; articulated_poly::MAX_WINDOWS];
            let Ok(iso) = articulated_poly::roots(&p, &y, &lengths, &mut found, &mut none) else {
                continue;
            };
            if iso.windows > 0 {
                continue;
            }
            let roots: Vec<articulated_poly::ArmRoot> = found[..iso.roots]
                .iter()
                .map(|r| articulated_poly::refine_root(&p, &y, &lengths, r).unwrap())
                .collect();
            let rho = p[0].hypot(p[1]);
            let alpha = p[1].atan2(p[0]);
            let shoulder = |t1: f64| {
                (rho > setup.l * (1.0 + 1e-6))
                    .then(|| usize::from(wrap_angle(t1 - alpha).abs() > 0.5 * PI))
            };
            // Around every root, and halfway between neighbours.
            let mut centres: Vec<f64> = roots.iter().map(|r| r.x[0]).collect();
            let mut sorted = centres.clone();
            sorted.sort_by(f64::total_cmp);
            centres.extend(sorted.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            for centre in centres {
                let (below, above) = (1e-4 * (0.2 + next()), 1e-4 * (0.2 + next()));
                let w = articulated_poly::Window {
                    lo: centre - below,
                    hi: centre + above,
                    shoulder: shoulder(centre),
                };
                let inside = |t1: f64| (t1 - w.lo).rem_euclid(TAU) <= w.hi - w.lo;
                let mut stats = CompleteSolve::empty(Reduction::Subdivision);
                let Some(got) = window_roots(&setup, [l1, l2, l3], &w, &mut stats) else {
                    // Only where C may vanish on the window (the c5 c6 = 0 family).
                    let t = Iv::new(w.lo, w.hi);
                    let c = t.cos().scale(y[1]).sub(t.sin().scale(y[0]));
                    assert!(c.contains_zero(), "window {w:?} not resolved, C = {c:?}");
                    continue;
                };
                windows_tried += 1;
                let expected: Vec<&articulated_poly::ArmRoot> =
                    roots.iter().filter(|r| inside(r.x[0])).collect();
                assert_eq!(
                    got.len(),
                    expected.len(),
                    "window {w:?}: {got:?} vs {expected:?}"
                );
                for r in expected {
                    roots_seen += 1;
                    let psi = r.x[1] + r.x[2];
                    assert!(
                        got.iter().any(|&(t1, g_psi, sigma)| {
                            wrap_angle(t1 - r.x[0]).abs() < 1e-8
                                && wrap_angle(g_psi - psi).abs() < 1e-8
                                && sigma == r.sigma
                        }),
                        "window {w:?}: root {r:?} not among {got:?}"
                    );
                    let t = Iv::new(w.lo, w.hi);
                    let a_ = t.cos().scale(p[1]).sub(t.sin().scale(p[0]));
                    let c = t.cos().scale(y[1]).sub(t.sin().scale(y[0]));
                    if let Some(intervals) = psi_from_equation_one(&setup, t, a_, c) {
                        assert!(
                            intervals.iter().any(|iv| {
                                let k = ((psi - iv.mid()) / TAU).round();
                                iv.lo <= psi - k * TAU && psi - k * TAU <= iv.hi
                            }),
                            "ψ = {psi} outside {intervals:?}"
                        );
                    }
                }
            }
        }
        assert!(
            windows_tried >= 200 && roots_seen >= 150,
            "{windows_tried} {roots_seen}"
        );
    }

    #[test]
    fn dual_numbers_match_finite_differences() {
        let art = Art {
            p: [0.7, -0.4, 0.9],
            y: [0.36, 0.48, 0.8],
            sl: 0.041,
            l1: 0.2,
            l2: 1.0,
            l3: 0.8,
            n_min: 0.0,
            skip: 0,
        };
        let x = Vector2::new(0.4, -1.1);
        let (_, j) = art.jacobian(x);
        let h = 1e-6;
        for k in 0..2 {
            let mut xp = x;
            let mut xm = x;
            xp[k] += h;
            xm[k] -= h;
            let fd = (art.value(xp) - art.value(xm)) / (2.0 * h);
            assert!(
                (fd - j.column(k)).amax() < 1e-8,
                "{fd:?} vs {:?}",
                j.column(k)
            );
        }
        // The interval evaluation encloses the point evaluation on a small box.
        let b = [Iv::new(0.39, 0.41), Iv::new(-1.11, -1.09)];
        let (fi, _) = art.residual(Dual::var(b[0], 0), Dual::var(b[1], 1));
        let fp = art.value(x);
        for k in 0..2 {
            assert!(fi[k].v.lo <= fp[k] && fp[k] <= fi[k].v.hi);
        }
    }

    /// A synthetic articulated solution: arm `(θ1, θ2, θ3)`, offset direction `u` (any unit
    /// vector: the orientation ŷ = 2(u·ẑ_F)u − ẑ_F is built from it), L = 0.041.
    fn synthetic(t: [f64; 3], u: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let (l1, l2, l3, l) = (0.2, 1.0, 0.8, 0.041);
        let (s1, c1) = t[0].sin_cos();
        let (s2, c2) = t[1].sin_cos();
        let (sp, cp) = (t[1] + t[2]).sin_cos();
        let reach = l1 + l2 * c2 + l3 * cp;
        let w = Vector3::new(c1 * reach, s1 * reach, l2 * s2 + l3 * sp);
        let z = Vector3::new(c1 * cp, s1 * cp, sp);
        let u = u.normalize();
        let y = 2.0 * u.dot(&z) * u - z;
        (w + l * u, y, z)
    }

    #[test]
    fn chart2_vanishes_at_true_solutions_and_matches_finite_differences() {
        // Near and at the wrist singularity: u almost / exactly ⟂ ẑ_F.
        let arm: [f64; 3] = [0.7, -0.4, 1.1];
        for tilt in [0.0, 1e-5, 0.03, 0.12] {
            let (sp, cp) = (arm[1] + arm[2]).sin_cos();
            let (s1, c1) = arm[0].sin_cos();
            let z = Vector3::new(c1 * cp, s1 * cp, sp);
            let perp = z.cross(&Vector3::z()).normalize();
            let u = perp + z * tilt;
            let (p, y, zf) = synthetic(arm, u);
            let helper = if y.x.abs() < 0.6 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            let ea = y.cross(&helper).normalize();
            let eb = y.cross(&ea);
            // (r, φ) of ẑ_F: ẑ_F = (−ŷ + r d)/s.
            let t = zf + y;
            let ratio = -zf.dot(&y);
            let dvec = t - y * (t.dot(&y));
            let r = dvec.norm() / ratio;
            // At r = 0 (ẑ_F = −ŷ) φ is the direction of u itself.
            let dir = if r < 1e-12 { u } else { dvec };
            let phi = dir.dot(&eb).atan2(dir.dot(&ea));
            let mut best = f64::INFINITY;
            for (rr, ph) in [(r, phi), (-r, phi + std::f64::consts::PI)] {
                for label in [1.0, -1.0] {
                    let near = ArtNear {
                        p: [p.x, p.y, p.z],
                        y: [y.x, y.y, y.z],
                        ea: [ea.x, ea.y, ea.z],
                        eb: [eb.x, eb.y, eb.z],
                        sl: label * 0.041,
                        eta: 1.0,
                        l1: 0.2,
                        l2: 1.0,
                        l3: 0.8,
                        skip: 0,
                    };
                    let x = Vector2::new(rr, ph);
                    let g = near.value(x);
                    best = best.min(g.amax());
                    let (_, j) = near.jacobian(x);
                    let h = 1e-6;
                    for k in 0..2 {
                        let mut xp = x;
                        let mut xm = x;
                        xp[k] += h;
                        xm[k] -= h;
                        let fd = (near.value(xp) - near.value(xm)) / (2.0 * h);
                        assert!((fd - j.column(k)).amax() < 1e-7, "{fd:?} vs {j:?}");
                    }
                    if g.amax() < 1e-12 {
                        assert!(j.determinant().abs() > 1e-6, "singular chart-2 root {j:?}");
                    }
                }
            }
            assert!(
                best < 1e-11,
                "tilt {tilt}: chart 2 misses the solution ({best:e})"
            );
        }
    }

    #[test]
    fn polynomial_roots_of_known_polynomials() {
        // (x − 0.3)(x + 0.5)(x − 0.9)(x² + 1): three simple roots in [−1, 1].
        let p = poly_mul(
            &poly_mul(&poly_mul(&[-0.3, 1.0], &[0.5, 1.0]), &[-0.9, 1.0]),
            &[1.0, 0.0, 1.0],
        );
        let r = real_roots(&p, -1.0, 1.0);
        assert_eq!(r.len(), 3, "{r:?}");
        for (a, b) in r.iter().zip([-0.5, 0.3, 0.9]) {
            assert!((a - b).abs() < 1e-14);
        }
        // A double root (tangency) is reported: (x − 0.25)² (x + 0.7).
        let p = poly_mul(&poly_mul(&[-0.25, 1.0], &[-0.25, 1.0]), &[0.7, 1.0]);
        let r = real_roots(&p, -1.0, 1.0);
        assert!(r.iter().any(|x| (x - 0.25).abs() < 1e-7), "{r:?}");
        assert!(r.iter().any(|x| (x + 0.7).abs() < 1e-14), "{r:?}");
        // Two close simple roots 1e-6 apart are both found.
        let p = poly_mul(&[-0.4, 1.0], &[-0.400001, 1.0]);
        assert_eq!(real_roots(&p, -1.0, 1.0).len(), 2);
        // No real roots.
        assert!(real_roots(&[1.0, 0.0, 1.0], -1.0, 1.0).is_empty());
    }
}
