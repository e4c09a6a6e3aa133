//! The validated robot model: what a TOML robot file means once every check has passed.
//!
//! All quantities are SI: lengths in metres, angles in radians, whatever unit the file used.
//! Joint variables are indices into the robot's joint vector (declaration order).

/// The Denavit–Hartenberg convention of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    /// Craig's modified DH (the paper's, and the default):
    /// `T_{i-1,i} = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i)`.
    Modified,
    /// Standard (distal) DH: `T_{i-1,i} = RotZ(theta_i) TransZ(d_i) TransX(a_i) RotX(alpha_i)`.
    Standard,
}

/// What a joint variable is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// An angle, radians. May appear only in the `alpha` and `theta` columns.
    Revolute,
    /// A length, metres. May appear only in the `a` and `d` columns.
    Prismatic,
}

/// Closed interval `[min, max]` in SI units (radians for revolute, metres for prismatic).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Lower bound.
    pub min: f64,
    /// Upper bound (`>= min`).
    pub max: f64,
}

impl Limits {
    /// Whether `x` lies in the closed interval.
    pub fn contains(&self, x: f64) -> bool {
        x >= self.min && x <= self.max
    }
}

/// A joint of the robot, in declaration order (the order of the joint vector everywhere).
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Unique name, as used in DH expressions.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Hard limits in SI units, if declared.
    pub limits: Option<Limits>,
}

/// One term `coeff * q[joint]` of an affine expression.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Term {
    /// Index of the joint variable in the joint vector.
    pub joint: usize,
    /// Dimensionless coefficient (never zero after validation).
    pub coeff: f64,
}

/// An affine expression `constant + sum(coeff_k * q[joint_k])` giving one DH value.
///
/// The constant is in SI units (radians in the angle columns, metres in the length columns).
/// Each joint appears at most once in `terms`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Affine {
    /// Constant part, SI units.
    pub constant: f64,
    /// Joint terms, at most one per joint, sorted by joint index.
    pub terms: Vec<Term>,
}

impl Affine {
    /// A constant expression.
    pub fn constant(value: f64) -> Self {
        Affine {
            constant: value,
            terms: Vec::new(),
        }
    }

    /// Evaluates the expression for the joint vector `q`.
    pub fn eval(&self, q: &[f64]) -> f64 {
        self.terms
            .iter()
            .fold(self.constant, |acc, t| acc + t.coeff * q[t.joint])
    }

    /// Whether the expression has no joint terms.
    pub fn is_constant(&self) -> bool {
        self.terms.is_empty()
    }

    /// Coefficient of joint `joint` (0 if absent).
    pub fn coeff_of(&self, joint: usize) -> f64 {
        self.terms
            .iter()
            .find(|t| t.joint == joint)
            .map_or(0.0, |t| t.coeff)
    }
}

/// The four DH columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Column {
    /// Link twist (angle). `alpha_{i-1}` in modified DH, `alpha_i` in standard DH.
    Alpha,
    /// Link length. `a_{i-1}` in modified DH, `a_i` in standard DH.
    A,
    /// Joint angle `theta_i`.
    Theta,
    /// Link offset `d_i`.
    D,
}

impl Column {
    /// All columns, in the order of the TOML keys.
    pub const ALL: [Column; 4] = [Column::Alpha, Column::A, Column::Theta, Column::D];

    /// The TOML key of the column.
    pub fn key(self) -> &'static str {
        match self {
            Column::Alpha => "alpha",
            Column::A => "a",
            Column::Theta => "theta",
            Column::D => "d",
        }
    }

    /// Whether the column holds an angle (else a length).
    pub fn is_angle(self) -> bool {
        matches!(self, Column::Alpha | Column::Theta)
    }
}

/// One row of the DH table.
#[derive(Clone, Debug, PartialEq)]
pub struct DhRow {
    /// The row's label (the paper's `i`: "1", ..., "7", "H"); defaults to its 1-based index.
    pub label: String,
    /// Twist, radians.
    pub alpha: Affine,
    /// Length, metres.
    pub a: Affine,
    /// Joint angle, radians.
    pub theta: Affine,
    /// Offset, metres.
    pub d: Affine,
}

impl DhRow {
    /// The expression in `column`.
    pub fn get(&self, column: Column) -> &Affine {
        match column {
            Column::Alpha => &self.alpha,
            Column::A => &self.a,
            Column::Theta => &self.theta,
            Column::D => &self.d,
        }
    }
}

/// A fixed rigid transform (base or tool): `p` in metres, `r` a proper rotation, row-major.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FixedTransform {
    /// Rotation matrix, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Translation, metres.
    pub translation: [f64; 3],
}

/// A named range of joint values that is not a hard limit (e.g. the commercial wrist's ±45°).
#[derive(Clone, Debug, PartialEq)]
pub struct NamedRange {
    /// Range name, as written in the file (`[ranges.<name>]`).
    pub name: String,
    /// Bounds per joint (joint index, interval in SI units), in joint order.
    pub bounds: Vec<(usize, Limits)>,
}

/// Closed-form regional-arm position solvers the `[ik]` section can name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmSolver {
    /// Table A.2: prismatic X, Y, Z.
    Cartesian,
    /// Table A.3.
    Cylindrical1,
    /// Table A.4.
    Cylindrical2,
    /// Table A.5.
    Spherical,
    /// Table A.6 (FTS-like articulated arm).
    Articulated,
    /// Craig's PUMA 560 arm (three revolute joints with shoulder offset), wrist centre at the
    /// forearm frame.
    Puma,
}

/// Closed-form wrist orientation solvers the `[ik]` section can name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WristSolver {
    /// Table A.1's double-universal-joint wrist (offset `L`, 4 solutions).
    Duj,
    /// A spherical wrist whose three axes meet at the forearm origin (2 solutions).
    Spherical,
}

/// Whole-robot closed forms the `[ik]` section can name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WholeSolver {
    /// Eq. 8: Cartesian arm + DUJ wrist.
    CartesianDuj,
    /// Eqs. 9–10: Cylindrical II arm + DUJ wrist.
    Cylindrical2Duj,
}

/// The `[ik]` section: how the robot splits into a regional arm and a wrist.
///
/// The forearm frame `{F}` is the frame after row `forearm_row` (0-based). If `split_theta`,
/// that row's `RotZ(theta)` is moved to the wrist side: in modified DH `RotZ(theta) TransZ(d)`
/// commute, so `{F}` = rows `..forearm_row` · `RotX(alpha) TransX(a) TransZ(d)` and the wrist
/// chain starts with `RotZ(theta)`. This is how Table A.6 row 4 (θ4 + 90° with d = L3) is split.
#[derive(Clone, Debug, PartialEq)]
pub struct IkSpec {
    /// 0-based index of the last row of the arm chain.
    pub forearm_row: usize,
    /// Whether the forearm row's theta belongs to the wrist chain.
    pub split_theta: bool,
    /// Regional arm solver.
    pub arm: ArmSolver,
    /// Wrist solver.
    pub wrist: WristSolver,
    /// Optional whole-robot closed form.
    pub whole: Option<WholeSolver>,
    /// Joint indices of the arm (in joint order).
    pub arm_joints: Vec<usize>,
    /// Joint indices of the wrist (in joint order).
    pub wrist_joints: Vec<usize>,
}

/// A named scalar parameter of the file (e.g. the wrist offset `L`), substituted at load time.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Name used in expressions.
    pub name: String,
    /// Value as written (metres when used in a length column, the file's angle unit in an
    /// angle column).
    pub value: f64,
}

/// A validated robot.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotModel {
    /// Robot name (`[robot] name`).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// DH convention of the table.
    pub convention: Convention,
    /// Joints in declaration order.
    pub joints: Vec<Joint>,
    /// Named parameters, in file order.
    pub parameters: Vec<Parameter>,
    /// DH rows, base to last frame.
    pub rows: Vec<DhRow>,
    /// Fixed transform from the world/base frame to frame 0, if any.
    pub base: Option<FixedTransform>,
    /// Fixed transform from the last DH frame to the tool frame, if any.
    pub tool: Option<FixedTransform>,
    /// Named (soft) ranges.
    pub ranges: Vec<NamedRange>,
    /// Arm/wrist decomposition for closed-form and iterative IK.
    pub ik: Option<IkSpec>,
}

impl RobotModel {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Index of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The named range called `name`.
    pub fn range(&self, name: &str) -> Option<&NamedRange> {
        self.ranges.iter().find(|r| r.name == name)
    }

    /// Value of the parameter called `name`.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.value)
    }
}
