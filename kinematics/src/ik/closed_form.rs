//! Whole-robot closed forms: the paper's Cartesian + DUJ (Eq. 8) and Cylindrical II + DUJ
//! (Eqs. 9–10) solutions, four each, and the decoupled arm + wrist solution for robots whose
//! wrist centre is fixed in the last frame (spherical wrists such as the PUMA 560's: 4 arm
//! branches × 2 = 8 solutions; the zero-offset DUJ robots: arm branches × 4).
//!
//! Poses are `T_base_last` (metres); `[base]` and `[tool]` transforms are handled (the paper's
//! formulas are applied in frame 0 to the hand frame `{H}`). Every returned [`Solution`] is
//! verified through forward kinematics (method [`Method::ClosedForm`], 0 iterations) and kept
//! only if it closes to [`ACCEPT_TOLERANCE`] in position and orientation.

use nalgebra::{Matrix3, Matrix4, Vector3};

use crate::ik::arm::ArmGeometry;
use crate::ik::structure::ik_structure;
use crate::ik::types::inverse_rigid;
use crate::ik::types::{IkError, Method, Solution, ValidPose, rotation, translation, verify};
use crate::ik::wrist::{
    DUJ_SINGULAR_C5C6, OffsetClass, WristGeometry, duj_c5c6, duj_from_offset, duj_inverse,
    duj_offset,
};
use crate::interpreter::fixed_matrix;
use crate::model::WholeSolver;
use crate::robot::Kinematics;

/// A closed-form solution is returned only if forward kinematics closes to this, metres and
/// radians.
pub const ACCEPT_TOLERANCE: f64 = 1e-9;

/// Verifies `q` and appends it to `out` if it closes to [`ACCEPT_TOLERANCE`].
fn push_verified(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
    q: Vec<f64>,
    out: &mut Vec<Solution>,
) {
    let s = verify(robot, pose, q, 0, Method::ClosedForm);
    if s.position_error <= ACCEPT_TOLERANCE && s.orientation_error <= ACCEPT_TOLERANCE {
        out.push(s);
    }
}

fn none_verified(what: &str) -> IkError {
    IkError::Singular(format!(
        "{what}: no candidate closed through forward kinematics to {ACCEPT_TOLERANCE:e} (near-singular pose)"
    ))
}

fn duj_parts(robot: &dyn Kinematics, wrist: &WristGeometry) -> Result<(f64, [usize; 3]), IkError> {
    match wrist {
        WristGeometry::Duj(w) => Ok((w.offset, w.joints)),
        WristGeometry::Spherical(_) => Err(IkError::Unsupported(format!(
            "robot `{}`: this closed form needs the DUJ wrist",
            robot.name()
        ))),
    }
}

/// Eq. 8, Cartesian arm + DUJ wrist: the forearm orientation is constant (`B_F_R = I` for
/// Table A.2, times the `[base]` rotation), so the wrist is solved first from
/// `F_R_H = B_F_Rᵀ B_R_H` (four solutions), then `(X, Y, Z) = P − L (K1, K2, c5 c6)`
/// (in the forearm frame). Four solutions; `(X, Y, Z)` takes two values (ERRATA).
///
/// Errors: bad pose; [`IkError::Unsupported`] unless `[ik]` is `cartesian` + `duj`;
/// [`IkError::Singular`] at the wrist singularity `c5 c6 = 0`.
pub fn cartesian_duj(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
) -> Result<Vec<Solution>, IkError> {
    cartesian_duj_valid(robot, &ValidPose::new(pose)?)
}

/// [`cartesian_duj`] for a pose checked once at the boundary ([`ValidPose`]).
pub(crate) fn cartesian_duj_valid(
    robot: &dyn Kinematics,
    valid: &ValidPose,
) -> Result<Vec<Solution>, IkError> {
    let pose = &valid.matrix();
    let arm = ArmGeometry::from_robot(robot)?;
    if arm.solver() != crate::model::ArmSolver::Cartesian {
        return Err(IkError::Unsupported(format!(
            "robot `{}`: Eq. 8 needs the Cartesian arm",
            robot.name()
        )));
    }
    let wrist = WristGeometry::from_robot(robot)?;
    let (l, wrist_joints) = duj_parts(robot, &wrist)?;
    let model = robot.model();
    let mut q = vec![0.0; robot.dof()];
    let t_f = robot
        .forearm_unchecked(&q)
        .ok_or_else(|| IkError::Unsupported("no forearm chain".into()))?;
    let r_f = rotation(&t_f);
    let tool_inv = model.tool.as_ref().map(|t| inverse_rigid(&fixed_matrix(t)));
    let t_h = match &tool_inv {
        Some(ti) => pose * ti,
        None => *pose,
    };
    let f_r_h = r_f.transpose() * rotation(&t_h);
    let p_h = translation(&t_h);
    let mut out = Vec::with_capacity(4);
    for theta in duj_inverse(&f_r_h)? {
        // Eq. 8, in the forearm frame's orientation.
        let p_f = p_h - r_f * duj_offset(&theta, l);
        let x = arm.solve_branch(&p_f, 0)?;
        arm.scatter(&x, &mut q);
        for (&j, &v) in wrist_joints.iter().zip(&theta) {
            q[j] = v;
        }
        push_verified(robot, pose, q.clone(), &mut out);
    }
    if out.is_empty() {
        return Err(none_verified("Eq. 8"));
    }
    Ok(out)
}

/// Eqs. 9–10, Cylindrical II arm + DUJ wrist, in frame 0 for the hand frame `{H}`:
/// `c5 c6 = σ sqrt((r32 + 1)/2)`, `h = P_Z − L c5 c6`, `A = P_X − L r12 / (2 c5 c6)`,
/// `B = P_Y − L r22 / (2 c5 c6)`, `θ = atan2(B, A)`, `r = sqrt(A² + B²)`, then the wrist from
/// `F_R_H = Rz(θ)ᵀ B_R_H`. `σ = +1` gives the principal pair (two wrist solutions), `σ = −1`
/// the reversed-offset pair: four solutions, all with `r > 0`.
///
/// Errors: bad pose; [`IkError::Unsupported`] unless `[ik]` is `cylindrical2` + `duj`;
/// [`IkError::Singular`] at the wrist singularity or with the forearm origin on the base
/// axis (`r = 0`).
pub fn cylindrical2_duj(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
) -> Result<Vec<Solution>, IkError> {
    cylindrical2_duj_valid(robot, &ValidPose::new(pose)?)
}

/// [`cylindrical2_duj`] for a pose checked once at the boundary ([`ValidPose`]).
pub(crate) fn cylindrical2_duj_valid(
    robot: &dyn Kinematics,
    valid: &ValidPose,
) -> Result<Vec<Solution>, IkError> {
    let pose = &valid.matrix();
    let arm = ArmGeometry::from_robot(robot)?;
    if arm.solver() != crate::model::ArmSolver::Cylindrical2 {
        return Err(IkError::Unsupported(format!(
            "robot `{}`: Eqs. 9–10 need the Cylindrical II arm",
            robot.name()
        )));
    }
    let wrist = WristGeometry::from_robot(robot)?;
    let (l, _) = duj_parts(robot, &wrist)?;
    let model = robot.model();
    let base = model.base.as_ref().map(fixed_matrix);
    let mut t0 = match &base {
        Some(b) => inverse_rigid(b) * pose,
        None => *pose,
    };
    if let Some(t) = &model.tool {
        t0 *= inverse_rigid(&fixed_matrix(t));
    }
    let r = rotation(&t0);
    let p = translation(&t0);
    let c5c6_abs = duj_c5c6(&r);
    if c5c6_abs < DUJ_SINGULAR_C5C6 {
        return Err(IkError::Singular(format!(
            "Eq. 9: c5·c6 = {c5c6_abs:.3e} (DUJ wrist singularity)"
        )));
    }
    let mut out = Vec::with_capacity(4);
    let mut q = vec![0.0; robot.dof()];
    for class in OffsetClass::BOTH {
        let c5c6 = class.sign() * c5c6_abs;
        let h = p.z - l * c5c6;
        let a = p.x - l * r[(0, 1)] / (2.0 * c5c6);
        let b = p.y - l * r[(1, 1)] / (2.0 * c5c6);
        // Forearm origin (r cθ, r sθ, h) = (A, B, h) in frame 0, back to the base frame.
        let p0 = Vector3::new(a, b, h);
        let p_f = match &base {
            Some(bt) => rotation(bt) * p0 + translation(bt),
            None => p0,
        };
        let x = arm.solve_branch(&p_f, 0)?;
        arm.scatter(&x, &mut q);
        let t_f = robot
            .forearm_unchecked(&q)
            .ok_or_else(|| IkError::Unsupported("no forearm chain".into()))?;
        let f_r_last = rotation(&t_f).transpose() * rotation(pose);
        for s in wrist.solve_class(&f_r_last, class)? {
            wrist.scatter(&s.angles, &mut q);
            push_verified(robot, pose, q.clone(), &mut out);
        }
    }
    if out.is_empty() {
        return Err(none_verified("Eqs. 9–10"));
    }
    Ok(out)
}

/// Whether `wrist` decouples position from orientation: a spherical wrist, or a DUJ wrist
/// with zero offset. Then `B_P_F = B_P_last − B_R_last · c` for a constant `c`
/// ([`decoupling_offset`]).
pub fn is_decoupled(wrist: &WristGeometry) -> bool {
    match wrist {
        WristGeometry::Duj(w) => w.offset == 0.0,
        WristGeometry::Spherical(_) => true,
    }
}

/// The constant `c` (metres, in the last frame) with `B_P_F = B_P_last − B_R_last c` for a
/// decoupled wrist; `None` for an offset DUJ wrist.
pub fn decoupling_offset(wrist: &WristGeometry) -> Option<Vector3<f64>> {
    match wrist {
        WristGeometry::Duj(w) if w.offset == 0.0 => Some(match &w.tool {
            // F_P_last = F_R_H p_t = F_R_last R_tᵀ p_t.
            Some((r, p)) => r.transpose() * p,
            None => Vector3::zeros(),
        }),
        WristGeometry::Duj(_) => None,
        WristGeometry::Spherical(w) => Some(w.centre_offset),
    }
}

/// Decoupled arm + wrist (Eqs. 4–5, Pieper): the wrist centre from the pose, every arm
/// branch in closed form, then every wrist solution for `F_R_last = B_R_Fᵀ B_R_last`.
/// PUMA 560: up to 4 × 2 = 8; zero-offset DUJ robots: arm branches × 4 (the twin and
/// reversed pairs coincide in pose when `L = 0` but are distinct joint vectors).
///
/// Errors: bad pose; [`IkError::Unsupported`] for an offset wrist or without `[ik]`;
/// [`IkError::Unreachable`] / [`IkError::Singular`] from the arm (every branch out of reach,
/// wrist centre on the first axis) or the DUJ wrist.
pub fn decoupled(robot: &dyn Kinematics, pose: &Matrix4<f64>) -> Result<Vec<Solution>, IkError> {
    decoupled_valid(robot, &ValidPose::new(pose)?)
}

/// [`decoupled`] for a pose checked once at the boundary ([`ValidPose`]).
pub(crate) fn decoupled_valid(
    robot: &dyn Kinematics,
    valid: &ValidPose,
) -> Result<Vec<Solution>, IkError> {
    let pose = &valid.matrix();
    let arm = ArmGeometry::from_robot(robot)?;
    let wrist = WristGeometry::from_robot(robot)?;
    let c = decoupling_offset(&wrist).ok_or_else(|| {
        IkError::Unsupported(format!(
            "robot `{}`: the wrist has an offset; use the iterative method",
            robot.name()
        ))
    })?;
    let r_t: Matrix3<f64> = rotation(pose);
    let p_f = translation(pose) - r_t * c;
    let mut out = Vec::with_capacity(8);
    let mut q = vec![0.0; robot.dof()];
    for b in arm.solve(&p_f)? {
        arm.scatter(&b.joints, &mut q);
        let t_f = robot
            .forearm_unchecked(&q)
            .ok_or_else(|| IkError::Unsupported("no forearm chain".into()))?;
        let f_r_last = rotation(&t_f).transpose() * r_t;
        for s in wrist.solve(&f_r_last)? {
            wrist.scatter(&s.angles, &mut q);
            push_verified(robot, pose, q.clone(), &mut out);
        }
    }
    if out.is_empty() {
        return Err(none_verified("decoupled arm + wrist"));
    }
    Ok(out)
}

/// The closed form the robot's `[ik]` section allows: the named whole-robot form
/// (`cartesian-duj`, `cylindrical2-duj`), else the decoupled solution if the wrist decouples.
/// `Ok(None)` if the robot has no closed form (offset wrist on another arm, or no `[ik]`).
pub fn solve(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
) -> Result<Option<Vec<Solution>>, IkError> {
    let Some(structure) = ik_structure(robot.model()).map_err(IkError::Unsupported)? else {
        return Ok(None);
    };
    match structure.whole {
        Some(WholeSolver::CartesianDuj) => return cartesian_duj(robot, pose).map(Some),
        Some(WholeSolver::Cylindrical2Duj) => return cylindrical2_duj(robot, pose).map(Some),
        None => {}
    }
    let wrist = WristGeometry::from_robot(robot)?;
    if is_decoupled(&wrist) {
        return decoupled(robot, pose).map(Some);
    }
    Ok(None)
}

/// The paper's DUJ wrist on its own (Table A.1 as the whole robot, three joints, no `[base]`
/// or `[tool]`), if `robot` is one: its joint indices of θ4, θ5, θ6 and the offset `L`.
pub fn bare_duj_wrist(robot: &dyn Kinematics) -> Option<([usize; 3], f64)> {
    let model = robot.model();
    if model.dof() != 3 || model.rows.len() != 5 || model.base.is_some() || model.tool.is_some() {
        return None;
    }
    let duj = crate::schema::classify::classify(model).duj_wrist?;
    (duj.first_row == 0).then_some((duj.joints, duj.offset))
}

/// Every solution of the DUJ wrist alone ([`bare_duj_wrist`]) for `pose`: the hand rotation
/// fixes the wrist up to its four solutions (ERRATA), and the hand position `P = L·u` fixes the
/// offset direction `u`, hence the two of them with that offset ([`duj_from_offset`], exact at
/// θ5 = ±90°). With `L = 0` the position must be the origin and all four solve the pose
/// ([`duj_inverse`]). Errors: a bad pose; [`IkError::Unreachable`] when `|P| ≠ L`;
/// [`IkError::Singular`] at θ6 = ±90° (with `L = 0`: at `c5 c6 = 0`), where θ5 (or θ4) is
/// free.
pub fn duj_wrist_alone(
    robot: &dyn Kinematics,
    pose: &Matrix4<f64>,
) -> Result<Vec<Solution>, IkError> {
    duj_wrist_alone_valid(robot, &ValidPose::new(pose)?)
}

/// [`duj_wrist_alone`] for a pose checked once at the boundary ([`ValidPose`]).
pub(crate) fn duj_wrist_alone_valid(
    robot: &dyn Kinematics,
    valid: &ValidPose,
) -> Result<Vec<Solution>, IkError> {
    let pose = &valid.matrix();
    let Some((joints, l)) = bare_duj_wrist(robot) else {
        return Err(IkError::Unsupported(format!(
            "{} is not the DUJ wrist alone",
            robot.name()
        )));
    };
    let r = rotation(pose);
    let p = translation(pose);
    const REACH: f64 = 1e-9;
    if (p.norm() - l.abs()).abs() > REACH {
        return Err(IkError::Unreachable {
            reason: format!(
                "the DUJ wrist's hand origin lies at distance L = {l} m from its centre; the pose asks for {:.6e} m",
                p.norm()
            ),
        });
    }
    let candidates: Vec<[f64; 3]> = if l == 0.0 {
        duj_inverse(&r)?.to_vec()
    } else {
        duj_from_offset(&r, &(p / l))?.to_vec()
    };
    let out: Vec<Solution> = candidates
        .into_iter()
        .map(|w| {
            let mut q = vec![0.0; 3];
            for (k, &j) in joints.iter().enumerate() {
                q[j] = w[k];
            }
            verify(robot, pose, q, 0, Method::ClosedForm)
        })
        .filter(|s| s.position_error <= 1e-9 && s.orientation_error <= 1e-9)
        .collect();
    if out.is_empty() {
        return Err(IkError::Unreachable {
            reason: "the hand rotation and offset direction are incompatible for the DUJ wrist (R ŷ ≠ 2 (u·ẑ) u − ẑ)".into(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::robot;

    #[test]
    fn cartesian_gives_four_with_two_positions() {
        let robot = robot("cartesian-duj");
        let q = [0.3, -0.2, 0.5, 1.0, 0.4, -0.3];
        let sols = cartesian_duj(&robot, &robot.fk_unchecked(&q)).unwrap();
        assert_eq!(sols.len(), 4);
        let xyz: Vec<[f64; 3]> = sols
            .iter()
            .map(|s| [s.joints[0], s.joints[1], s.joints[2]])
            .collect();
        assert!((Vector3::from(xyz[0]) - Vector3::from(xyz[1])).norm() < 1e-15);
        assert!((Vector3::from(xyz[2]) - Vector3::from(xyz[3])).norm() < 1e-15);
        // The two positions differ by 2 L u.
        assert!(((Vector3::from(xyz[0]) - Vector3::from(xyz[2])).norm() - 0.082).abs() < 1e-12);
    }

    #[test]
    fn wrong_robot_is_unsupported() {
        let robot = robot("spherical-duj");
        let pose = robot.fk_unchecked(&[0.1, 0.2, 0.8, 0.0, 0.1, 0.1]);
        assert!(matches!(
            cartesian_duj(&robot, &pose),
            Err(IkError::Unsupported(_))
        ));
        assert!(matches!(
            cylindrical2_duj(&robot, &pose),
            Err(IkError::Unsupported(_))
        ));
        assert!(matches!(
            decoupled(&robot, &pose),
            Err(IkError::Unsupported(_))
        ));
        assert_eq!(solve(&robot, &pose).unwrap(), None);
    }
}
