//! Regional-arm position inverses: the forearm origin `B_P_F` → the three arm joints, every
//! branch, in closed form (Appendix of Williams 1999 with the ERRATA's corrected formulas, and
//! Craig's PUMA 560 arm).
//!
//! Two layers:
//! - pure functions in the reference tables' own variables and frame 0 ([`cartesian`],
//!   [`cylindrical`], [`spherical`], [`articulated`], [`puma`]), each taking the forearm origin
//!   `p` in frame 0 (metres) and a branch index;
//! - [`ArmGeometry`], built from a robot's DH rows ([`crate::ik::structure`]: link lengths and
//!   joint offsets are read from the rows, never hard-coded), which applies the `[base]`
//!   transform and the rows' joint offsets and maps the variables to joint-vector indices.
//!
//! Branches (stable indices, so the iterative method can follow one branch):
//! - cartesian, cylindrical I and II: one branch (`r > 0` for the cylindrical arms, as Table 1
//!   assumes; the `r < 0` mirror is not returned).
//! - spherical: `0` = `(θ, φ, r)` with `θ = atan2(P_Y, P_X)`, `φ = atan2(P_Z, P_X cθ + P_Y sθ)`
//!   (ERRATA's corrected φ), `1` = `(θ + π, π − φ, r)`.
//! - articulated (Table A.6, `{F}` = rows 1–3 · `RotX(90°) TransZ(L3)`): branch `b`, shoulder
//!   `b >> 1` (`θ1 = atan2(P_Y, P_X)` or `+ π`), elbow `b & 1` (the `±` in
//!   `θ23 = atan2(P_Z, K3) ± acos(M / sqrt(K3² + P_Z²))`, `+` for 0), with
//!   `K3 = P_X c1 + P_Y s1 − L1`, `M = (K3² + P_Z² + L3² − L2²)/(2 L3)`,
//!   `θ2 = atan2(P_Z − L3 s23, K3 − L3 c23)`, `θ3 = θ23 − θ2`.
//! - PUMA 560 (Craig's modified DH, `{F}` = the wrist centre): shoulder `b >> 1` (the `±` of
//!   `sqrt(ρ² − d3²)` in θ1, `+` for 0), elbow `b & 1` (the `±` in θ3, `+` for 0).
//!
//! Degenerate positions are reported, never returned as NaN: a wrist centre on the first
//! joint axis (θ or θ1 undefined) is [`IkError::Singular`]; a branch out of reach is
//! [`IkError::Unreachable`]. Angles are radians wrapped to `[-π, π)`, lengths metres.

use nalgebra::{Matrix3, Vector3};

use crate::ik::structure::{ArmLengths, ArmStructure, ik_structure};
use crate::ik::types::{IkError, wrap_angle};
use crate::model::{ArmSolver, JointKind, RobotModel};
use crate::robot::Kinematics;

/// Distance from the first joint axis (metres) below which the arm's first angle is treated
/// as undefined ([`IkError::Singular`]).
pub const AXIS_TOLERANCE: f64 = 1e-12;

/// Slack on `|cos| ≤ 1` (and on square roots of small negatives) accepted as round-off at the
/// boundary of an arm's reach; beyond it the branch is [`IkError::Unreachable`].
pub const REACH_TOLERANCE: f64 = 1e-12;

fn unreachable(reason: String) -> IkError {
    IkError::Unreachable { reason }
}

fn check_point(p: &Vector3<f64>) -> Result<(), IkError> {
    for (row, &value) in p.iter().enumerate() {
        if !value.is_finite() {
            return Err(IkError::NonFinitePose { row, col: 3, value });
        }
    }
    Ok(())
}

/// Table A.2: `(X, Y, Z)` = the forearm origin (the Cartesian arm's forearm frame is the base
/// frame translated). One branch.
pub fn cartesian(p: &Vector3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

/// Tables A.3 / A.4 (both cylindrical arms put the forearm origin at `(r cθ, r sθ, h)`):
/// `(h, θ, r) = (P_Z, atan2(P_Y, P_X), hypot(P_X, P_Y))`, the `r > 0` branch. Errors:
/// [`IkError::Singular`] if the point is within [`AXIS_TOLERANCE`] of the Z axis.
pub fn cylindrical(p: &Vector3<f64>) -> Result<[f64; 3], IkError> {
    check_point(p)?;
    let r = p.x.hypot(p.y);
    if r < AXIS_TOLERANCE {
        return Err(IkError::Singular(format!(
            "cylindrical arm: forearm origin on the base axis (r = {r:.3e} m), θ undefined"
        )));
    }
    Ok([p.z, p.y.atan2(p.x), r])
}

/// Table A.5, branch 0 or 1 (see the module docs): `(θ, φ, r)`. Errors: [`IkError::Singular`]
/// on the base axis (the pole φ = ±90°, θ undefined).
pub fn spherical(p: &Vector3<f64>, branch: usize) -> Result<[f64; 3], IkError> {
    check_point(p)?;
    let rho = p.x.hypot(p.y);
    if rho < AXIS_TOLERANCE {
        return Err(IkError::Singular(format!(
            "spherical arm: forearm origin on the base axis ({rho:.3e} m from it), θ undefined"
        )));
    }
    let r = p.norm();
    let theta = p.y.atan2(p.x);
    // P_X cθ + P_Y sθ = ρ for this θ.
    let phi = p.z.atan2(rho);
    Ok(match branch {
        0 => [theta, phi, r],
        1 => [
            wrap_angle(theta + std::f64::consts::PI),
            wrap_angle(std::f64::consts::PI - phi),
            r,
        ],
        _ => return Err(bad_branch("spherical", branch, 2)),
    })
}

fn bad_branch(arm: &str, branch: usize, count: usize) -> IkError {
    IkError::Unsupported(format!(
        "{arm} arm has {count} branches, branch {branch} requested"
    ))
}

/// Table A.6 (ERRATA's corrected θ23), branch `0..4` (see the module docs): `(θ1, θ2, θ3)` with
/// link lengths `l1, l2, l3` (metres). Errors: [`IkError::Singular`] on the first joint axis,
/// [`IkError::Unreachable`] if this branch cannot reach `p`.
pub fn articulated(
    p: &Vector3<f64>,
    l1: f64,
    l2: f64,
    l3: f64,
    branch: usize,
) -> Result<[f64; 3], IkError> {
    let (mut t1, k3, d, m) = match articulated_reach(p, l1, l2, l3, branch) {
        Ok(r) => r,
        Err(Failure::NonFinite(row, value)) => {
            return Err(IkError::NonFinitePose { row, col: 3, value });
        }
        Err(Failure::BadBranch) => return Err(bad_branch("articulated", branch, 4)),
        Err(Failure::OnAxis(rho)) => {
            return Err(IkError::Singular(format!(
                "articulated arm: forearm origin on joint 1's axis ({rho:.3e} m from it), θ1 undefined"
            )));
        }
        Err(Failure::OutOfReach(m, d)) => {
            return Err(unreachable(format!(
                "articulated arm branch {branch}: |M| = {:.6} m > sqrt(K3² + P_Z²) = {d:.6} m",
                m.abs()
            )));
        }
    };
    if branch >> 1 != 0 {
        t1 += std::f64::consts::PI;
    }
    let pz = p.z;
    let c = (m / d).clamp(-1.0, 1.0).acos();
    let t23 = pz.atan2(k3) + if branch & 1 == 0 { c } else { -c };
    let (s23, c23) = t23.sin_cos();
    let t2 = (pz - l3 * s23).atan2(k3 - l3 * c23);
    Ok([wrap_angle(t1), wrap_angle(t2), wrap_angle(t23 - t2)])
}

/// Why an arm evaluation failed, without the message (cheap to build: the reach tests of the
/// iterative method's restarts build no error).
#[derive(Clone, Copy, Debug)]
enum Failure {
    /// Entry `row` of the point is not finite.
    NonFinite(usize, f64),
    /// No such branch.
    BadBranch,
    /// The point is this far (metres) from the first joint axis, below [`AXIS_TOLERANCE`].
    OnAxis(f64),
    /// `|M| > D` (metres): out of the branch's reach.
    OutOfReach(f64, f64),
}

/// The articulated arm's tests of [`articulated`], and what its solution goes on from:
/// `(atan2(P_Y, P_X), K3, D = hypot(K3, P_Z), M)`.
fn articulated_reach(
    p: &Vector3<f64>,
    l1: f64,
    l2: f64,
    l3: f64,
    branch: usize,
) -> Result<(f64, f64, f64, f64), Failure> {
    for (row, &value) in p.iter().enumerate() {
        if !value.is_finite() {
            return Err(Failure::NonFinite(row, value));
        }
    }
    if branch >= 4 {
        return Err(Failure::BadBranch);
    }
    let rho = p.x.hypot(p.y);
    if rho < AXIS_TOLERANCE {
        return Err(Failure::OnAxis(rho));
    }
    let t1 = p.y.atan2(p.x);
    // K3 = P_X c1 + P_Y s1 − L1 = ±ρ − L1.
    let k3 = if branch >> 1 == 0 {
        rho - l1
    } else {
        -rho - l1
    };
    let pz = p.z;
    let d = k3.hypot(pz);
    let m = (k3 * k3 + pz * pz + l3 * l3 - l2 * l2) / (2.0 * l3);
    if d < AXIS_TOLERANCE || m.abs() > d * (1.0 + REACH_TOLERANCE) {
        return Err(Failure::OutOfReach(m, d));
    }
    Ok((t1, k3, d, m))
}

/// Craig's PUMA 560 arm (modified DH: rows `(0, 0, θ1, 0)`, `(−90°, 0, θ2, 0)`,
/// `(0, a2, θ3, d3)`, then `RotX(−90°) TransX(a3) TransZ(d4)` to the wrist centre), branch
/// `0..4` (see the module docs): `(θ1, θ2, θ3)`. The forearm origin in frame 0 is
/// `Rz(θ1)·(c2 v_x − s2 v_y, d3, −s2 v_x − c2 v_y)` with `v = (a2 + a3 c3 − d4 s3,
/// a3 s3 + d4 c3)`. Errors: [`IkError::Unreachable`] if this branch cannot reach `p`,
/// [`IkError::Singular`] on joint 1's axis with `d3 = 0`.
pub fn puma(
    p: &Vector3<f64>,
    a2: f64,
    a3: f64,
    d3: f64,
    d4: f64,
    branch: usize,
) -> Result<[f64; 3], IkError> {
    check_point(p)?;
    if branch >= 4 {
        return Err(bad_branch("puma", branch, 4));
    }
    let rho2 = p.x * p.x + p.y * p.y;
    let rho = rho2.sqrt();
    if rho < AXIS_TOLERANCE {
        return Err(IkError::Singular(format!(
            "PUMA arm: wrist centre on joint 1's axis ({rho:.3e} m from it), θ1 undefined"
        )));
    }
    // −s1 P_X + c1 P_Y = d3.
    let disc1 = rho2 - d3 * d3;
    if disc1 < -REACH_TOLERANCE * rho2.max(1.0) {
        return Err(unreachable(format!(
            "PUMA arm: wrist centre {rho:.6} m from joint 1's axis, inside the shoulder offset d3 = {d3} m"
        )));
    }
    let root1 = disc1.max(0.0).sqrt();
    let root1 = if branch >> 1 == 0 { root1 } else { -root1 };
    let t1 = p.y.atan2(p.x) - d3.atan2(root1);
    // a3 c3 − d4 s3 = K.
    let k = (p.norm_squared() - a2 * a2 - a3 * a3 - d3 * d3 - d4 * d4) / (2.0 * a2);
    let rr = a3 * a3 + d4 * d4;
    let disc3 = rr - k * k;
    if disc3 < -REACH_TOLERANCE * rr.max(1.0) {
        return Err(unreachable(format!(
            "PUMA arm branch {branch}: |K| = {:.6} m > sqrt(a3² + d4²) = {:.6} m",
            k.abs(),
            rr.sqrt()
        )));
    }
    let root3 = disc3.max(0.0).sqrt();
    let root3 = if branch & 1 == 0 { root3 } else { -root3 };
    // a3 c3 − d4 s3 = sqrt(a3² + d4²) sin(atan2(a3, d4) − θ3) = K (Craig Eq. 4.65).
    let t3 = a3.atan2(d4) - k.atan2(root3);
    let (s3, c3) = t3.sin_cos();
    let vx = a2 + a3 * c3 - d4 * s3;
    let vy = a3 * s3 + d4 * c3;
    let (s1, c1) = t1.sin_cos();
    let p1x = c1 * p.x + s1 * p.y;
    let t2 = (-p.z).atan2(p1x) - vy.atan2(vx);
    Ok([wrap_angle(t1), wrap_angle(t2), wrap_angle(t3)])
}

/// One reachable arm branch: its stable index and the arm joint values (order of
/// [`ArmGeometry::joints`], radians / metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmBranch {
    /// Branch index (see the module docs).
    pub branch: usize,
    /// Arm joint values, in the order of [`ArmGeometry::joints`].
    pub joints: [f64; 3],
}

/// A robot's regional arm, as its `[ik]` section names it, with the lengths and joint offsets
/// read from its DH rows and its `[base]` transform.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmGeometry {
    structure: ArmStructure,
    revolute: [bool; 3],
    /// `[base]` transform (rotation, translation), if any.
    base: Option<(Matrix3<f64>, Vector3<f64>)>,
}

impl ArmGeometry {
    /// Reads the arm of `model` (checking its DH structure). Errors: [`IkError::Unsupported`]
    /// without an `[ik]` section or with a structure mismatch.
    pub fn from_model(model: &RobotModel) -> Result<Self, IkError> {
        let structure = ik_structure(model)
            .map_err(IkError::Unsupported)?
            .ok_or_else(|| {
                IkError::Unsupported(format!(
                    "robot `{}` has no [ik] section (arm/wrist split)",
                    model.name
                ))
            })?
            .arm;
        let revolute = structure
            .joints
            .map(|j| model.joints[j].kind == JointKind::Revolute);
        let base = model.base.as_ref().map(|t| {
            let r = &t.rotation;
            (
                Matrix3::new(
                    r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
                ),
                Vector3::new(t.translation[0], t.translation[1], t.translation[2]),
            )
        });
        Ok(ArmGeometry {
            structure,
            revolute,
            base,
        })
    }

    /// Reads the arm of `robot`'s model; see [`ArmGeometry::from_model`].
    pub fn from_robot(robot: &dyn Kinematics) -> Result<Self, IkError> {
        Self::from_model(robot.model())
    }

    /// The solver named in `[ik] arm`.
    pub fn solver(&self) -> ArmSolver {
        self.structure.solver
    }

    /// Joint-vector indices of the arm variables, in the reference table's order (see
    /// [`ArmStructure::joints`]).
    pub fn joints(&self) -> [usize; 3] {
        self.structure.joints
    }

    /// Link lengths read from the DH rows.
    pub fn lengths(&self) -> ArmLengths {
        self.structure.lengths
    }

    /// Number of branches of this arm (1, 1, 1, 2, 4, 4 for cartesian, cylindrical I and II,
    /// spherical, articulated, PUMA).
    pub fn branch_count(&self) -> usize {
        match self.structure.solver {
            ArmSolver::Cartesian | ArmSolver::Cylindrical1 | ArmSolver::Cylindrical2 => 1,
            ArmSolver::Spherical => 2,
            ArmSolver::Articulated | ArmSolver::Puma => 4,
        }
    }

    /// The forearm origin in frame 0 (the frame before the first DH row) from `B_P_F` in the
    /// robot's base frame.
    pub fn to_frame0(&self, p_f: &Vector3<f64>) -> Vector3<f64> {
        match &self.base {
            Some((r, t)) => r.transpose() * (p_f - t),
            None => *p_f,
        }
    }

    /// The arm joint values of `branch` placing the forearm origin at `p_f` (metres, robot
    /// base frame, `[base]` included, as `Kinematics::forearm_unchecked` reports it).
    /// Errors: [`IkError::Unreachable`], [`IkError::Singular`] (see the module docs),
    /// [`IkError::Unsupported`] for a branch index `>=` [`ArmGeometry::branch_count`].
    pub fn solve_branch(&self, p_f: &Vector3<f64>, branch: usize) -> Result<[f64; 3], IkError> {
        let p = self.to_frame0(p_f);
        let x = match (self.structure.solver, self.structure.lengths) {
            (ArmSolver::Cartesian, _) => {
                check_point(&p)?;
                if branch != 0 {
                    return Err(bad_branch("cartesian", branch, 1));
                }
                cartesian(&p)
            }
            (ArmSolver::Cylindrical1 | ArmSolver::Cylindrical2, _) => {
                if branch != 0 {
                    return Err(bad_branch("cylindrical", branch, 1));
                }
                cylindrical(&p)?
            }
            (ArmSolver::Spherical, _) => spherical(&p, branch)?,
            (ArmSolver::Articulated, ArmLengths::Articulated { l1, l2, l3 }) => {
                articulated(&p, l1, l2, l3, branch)?
            }
            (ArmSolver::Puma, ArmLengths::Puma { a2, a3, d3, d4 }) => {
                puma(&p, a2, a3, d3, d4, branch)?
            }
            (solver, _) => {
                return Err(IkError::Unsupported(format!(
                    "arm solver {} does not match the arm lengths read from the table",
                    crate::schema::structure::arm_name(solver)
                )));
            }
        };
        let mut out = [0.0; 3];
        for k in 0..3 {
            let v = x[k] - self.structure.offsets[k];
            out[k] = if self.revolute[k] { wrap_angle(v) } else { v };
        }
        Ok(out)
    }

    /// Whether [`ArmGeometry::solve_branch`] succeeds for `p_f` and `branch`, answered
    /// without building its error (the articulated arm's tests alone; the other arms solve).
    pub fn reaches(&self, p_f: &Vector3<f64>, branch: usize) -> bool {
        match (self.structure.solver, self.structure.lengths) {
            (ArmSolver::Articulated, ArmLengths::Articulated { l1, l2, l3 }) => {
                articulated_reach(&self.to_frame0(p_f), l1, l2, l3, branch).is_ok()
            }
            _ => self.solve_branch(p_f, branch).is_ok(),
        }
    }

    /// Every reachable branch for the forearm origin `p_f` (robot base frame), in branch
    /// order. Errors: [`IkError::Singular`] if the arm is singular there, otherwise
    /// [`IkError::Unreachable`] if no branch reaches it.
    pub fn solve(&self, p_f: &Vector3<f64>) -> Result<Vec<ArmBranch>, IkError> {
        let mut out = Vec::with_capacity(self.branch_count());
        let mut last_err = None;
        for branch in 0..self.branch_count() {
            match self.solve_branch(p_f, branch) {
                Ok(joints) => out.push(ArmBranch { branch, joints }),
                Err(e @ IkError::Unreachable { .. }) => last_err = Some(e),
                Err(e) => return Err(e),
            }
        }
        if out.is_empty() {
            return Err(last_err.unwrap_or_else(|| unreachable("no arm branch".into())));
        }
        Ok(out)
    }

    /// Writes arm joint values (order of [`ArmGeometry::joints`]) into a joint vector.
    pub fn scatter(&self, arm: &[f64; 3], q: &mut [f64]) {
        for (&j, &v) in self.structure.joints.iter().zip(arm) {
            q[j] = v;
        }
    }
}

/// Every reachable branch of `robot`'s arm for the forearm origin `p_f` (metres, robot base
/// frame): a convenience for [`ArmGeometry::from_robot`] + [`ArmGeometry::solve`].
pub fn arm_inverse(robot: &dyn Kinematics, p_f: &Vector3<f64>) -> Result<Vec<ArmBranch>, IkError> {
    ArmGeometry::from_robot(robot)?.solve(p_f)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ik::types::translation;
    use crate::test_support::{lcg, robot};

    /// `reaches` is `solve_branch(..).is_ok()` on points inside, outside and on the axis of
    /// every arm's reach, for every branch index (also one past the last).
    #[test]
    fn reaches_agrees_with_solve_branch() {
        for name in [
            "articulated-duj",
            "cylindrical1-duj",
            "spherical-duj",
            "puma560",
        ] {
            let robot = robot(name);
            let arm = ArmGeometry::from_robot(&robot).unwrap();
            let mut s = 7;
            let (mut yes, mut no) = (0, 0);
            for k in 0..2000 {
                let scale = [0.3, 1.0, 2.5, 4.0][k % 4];
                let mut p = Vector3::new(
                    scale * lcg(&mut s),
                    scale * lcg(&mut s),
                    scale * lcg(&mut s),
                );
                if k % 97 == 0 {
                    p.x = 0.0;
                    p.y = 0.0;
                }
                if k % 331 == 0 {
                    p.z = f64::NAN;
                }
                for branch in 0..=arm.branch_count() {
                    let ok = arm.solve_branch(&p, branch).is_ok();
                    assert_eq!(arm.reaches(&p, branch), ok, "{name} {p:?} branch {branch}");
                    if ok { yes += 1 } else { no += 1 }
                }
            }
            assert!(yes > 100 && no > 100, "{name}: {yes} reached, {no} not");
        }
    }

    /// For random arm configurations: every branch reaches the same forearm origin through
    /// the interpreter's forearm chain, and the generating configuration is one of them.
    fn round_trip(name: &str, expected_branches: usize) {
        let robot = robot(name);
        let arm = ArmGeometry::from_robot(&robot).unwrap();
        assert_eq!(arm.branch_count(), expected_branches);
        let mut s = 99;
        let mut total = 0;
        for _ in 0..500 {
            let mut q: Vec<f64> = (0..6).map(|_| 3.0 * lcg(&mut s)).collect();
            for (k, &j) in arm.joints().iter().enumerate() {
                if !arm.revolute[k] {
                    q[j] = if name.contains("cartesian") {
                        lcg(&mut s)
                    } else {
                        0.2 + 1.2 * (0.5 + 0.5 * lcg(&mut s))
                    };
                }
            }
            let p = translation(&robot.forearm_unchecked(&q).unwrap());
            let sols = arm.solve(&p).unwrap();
            total += sols.len();
            let mut found = false;
            for b in &sols {
                let mut qq = q.clone();
                arm.scatter(&b.joints, &mut qq);
                let p2 = translation(&robot.forearm_unchecked(&qq).unwrap());
                assert!((p2 - p).norm() < 1e-12, "{name} branch {} {q:?}", b.branch);
                found |= arm.joints().iter().enumerate().all(|(k, &j)| {
                    let d = b.joints[k] - q[j];
                    (if arm.revolute[k] { wrap_angle(d) } else { d }).abs() < 1e-9
                });
            }
            assert!(
                found,
                "{name}: generating configuration not among {sols:?} for {q:?}"
            );
        }
        assert!(total >= 500);
    }

    #[test]
    fn cartesian_round_trip() {
        round_trip("cartesian-duj", 1);
    }

    #[test]
    fn cylindrical_round_trips() {
        round_trip("cylindrical1-duj", 1);
        round_trip("cylindrical2-duj", 1);
    }

    #[test]
    fn spherical_round_trip() {
        round_trip("spherical-duj", 2);
    }

    #[test]
    fn articulated_round_trip() {
        round_trip("articulated-duj", 4);
    }

    #[test]
    fn puma_round_trip() {
        round_trip("puma560", 4);
    }

    #[test]
    fn spherical_corrected_phi_where_cos_theta_negative() {
        // θ = 150°, φ = 30°: the printed atan(P_Z cθ / P_X) gives the wrong quadrant here.
        let (t, f, r) = (150f64.to_radians(), 30f64.to_radians(), 1.0);
        let p = Vector3::new(r * t.cos() * f.cos(), r * t.sin() * f.cos(), r * f.sin());
        let x = spherical(&p, 0).unwrap();
        assert!((x[0] - t).abs() < 1e-14 && (x[1] - f).abs() < 1e-14 && (x[2] - r).abs() < 1e-14);
    }

    #[test]
    fn degenerate_inputs_are_typed_errors() {
        let on_axis = Vector3::new(0.0, 0.0, 0.7);
        assert!(matches!(cylindrical(&on_axis), Err(IkError::Singular(_))));
        assert!(matches!(spherical(&on_axis, 0), Err(IkError::Singular(_))));
        assert!(matches!(
            articulated(&on_axis, 0.2, 1.0, 0.8, 0),
            Err(IkError::Singular(_))
        ));
        let far = Vector3::new(5.0, 0.0, 0.0);
        assert!(matches!(
            articulated(&far, 0.2, 1.0, 0.8, 0),
            Err(IkError::Unreachable { .. })
        ));
        let nan = Vector3::new(f64::NAN, 0.0, 0.0);
        assert!(matches!(
            cylindrical(&nan),
            Err(IkError::NonFinitePose { .. })
        ));
        let robot = robot("articulated-duj");
        let arm = ArmGeometry::from_robot(&robot).unwrap();
        assert!(matches!(arm.solve(&far), Err(IkError::Unreachable { .. })));
        assert!(matches!(
            arm.solve_branch(&far, 7),
            Err(IkError::Unsupported(_))
        ));
        let ur5e = self::robot("ur5e");
        assert!(matches!(
            ArmGeometry::from_robot(&ur5e),
            Err(IkError::Unsupported(_))
        ));
    }
}
