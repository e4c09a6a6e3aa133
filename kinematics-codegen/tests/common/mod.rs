//! Shared test helpers: robot models, a naive 4×4 reference, a tiny deterministic RNG.

#![allow(dead_code, clippy::needless_range_loop)] // index-based reference math, shared by several tests

use kinematics_schema::model::{
    Affine, Convention, DhRow, FixedTransform, Joint, JointKind, RobotModel, Term,
};

/// Every robot file of the workspace, parsed.
pub fn workspace_robots() -> Vec<(String, RobotModel)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/toml");
    let mut out = Vec::new();
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .expect("robots/toml exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    for path in paths {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let model = kinematics_schema::parse_file(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        out.push((name, model));
    }
    out
}

pub fn affine(constant: f64, terms: &[(usize, f64)]) -> Affine {
    Affine {
        constant,
        terms: terms
            .iter()
            .map(|&(joint, coeff)| Term { joint, coeff })
            .collect(),
    }
}

pub fn row(alpha: Affine, a: Affine, theta: Affine, d: Affine) -> DhRow {
    DhRow {
        label: String::new(),
        alpha,
        a,
        theta,
        d,
    }
}

fn rpy(r: f64, p: f64, y: f64) -> [[f64; 3]; 3] {
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// A hand-built standard-DH robot exercising everything the files may not: mixed joint kinds,
/// composite and scaled angles, variables in alpha and a, coefficients, base and tool.
pub fn exotic_standard() -> RobotModel {
    let joints = ["j0", "j1", "j2", "j3", "j4", "j5"]
        .iter()
        .zip([
            JointKind::Revolute,
            JointKind::Prismatic,
            JointKind::Revolute,
            JointKind::Revolute,
            JointKind::Prismatic,
            JointKind::Revolute,
        ])
        .map(|(n, kind)| Joint {
            name: n.to_string(),
            kind,
            limits: None,
        })
        .collect();
    let deg = std::f64::consts::PI / 180.0;
    RobotModel {
        name: "exotic".into(),
        description: String::new(),
        convention: Convention::Standard,
        joints,
        parameters: vec![],
        rows: vec![
            row(
                affine(90.0 * deg, &[]),
                affine(0.1, &[]),
                affine(0.0, &[(0, 1.0)]),
                affine(0.3, &[(1, 1.0)]),
            ),
            row(
                affine(-90.0 * deg, &[(2, 1.0)]),
                affine(0.0, &[(4, 0.5)]),
                affine(30.0 * deg, &[(0, -1.0)]),
                affine(0.0, &[]),
            ),
            row(
                affine(0.0, &[]),
                affine(0.2, &[]),
                affine(90.0 * deg, &[(2, 1.0), (3, 1.0)]),
                affine(0.0, &[(4, -2.0)]),
            ),
            row(
                affine(180.0 * deg, &[]),
                affine(0.0, &[]),
                affine(0.0, &[(5, 2.0)]),
                affine(0.05, &[]),
            ),
            row(
                affine(0.0, &[]),
                affine(0.0, &[]),
                affine(-90.0 * deg, &[(3, -1.0)]),
                affine(0.0, &[]),
            ),
        ],
        base: Some(FixedTransform {
            rotation: rpy(0.0, 0.0, 90.0 * deg),
            translation: [0.5, -0.25, 1.0],
        }),
        tool: Some(FixedTransform {
            rotation: rpy(0.3, -0.2, 0.1),
            translation: [0.0, 0.02, 0.1],
        }),
        ranges: vec![],
        ik: None,
    }
}

/// The same kind of robot in modified DH, with 4 joints (no determinant).
pub fn exotic_modified() -> RobotModel {
    let mut m = exotic_standard();
    m.name = "exotic-modified".into();
    m.convention = Convention::Modified;
    m.joints.truncate(4);
    m.rows = vec![
        row(
            affine(0.0, &[]),
            affine(0.0, &[(1, 1.0)]),
            affine(0.0, &[(0, 1.0)]),
            affine(0.1, &[]),
        ),
        row(
            affine(90.0_f64.to_radians(), &[(2, -1.0)]),
            affine(0.3, &[]),
            affine(0.7, &[(0, 1.0)]),
            affine(0.0, &[(1, 3.0)]),
        ),
        row(
            affine(-90.0_f64.to_radians(), &[]),
            affine(0.0, &[]),
            affine(0.0, &[(3, 1.0)]),
            affine(0.2, &[]),
        ),
    ];
    m
}

pub type Mat4 = [[f64; 4]; 4];

pub fn mul(a: &Mat4, b: &Mat4) -> Mat4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

pub fn identity() -> Mat4 {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

pub fn rot_x(t: f64) -> Mat4 {
    let (s, c) = t.sin_cos();
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, c, -s, 0.0],
        [0.0, s, c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

pub fn rot_z(t: f64) -> Mat4 {
    let (s, c) = t.sin_cos();
    [
        [c, -s, 0.0, 0.0],
        [s, c, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

pub fn trans(x: f64, z: f64) -> Mat4 {
    let mut m = identity();
    m[0][3] = x;
    m[2][3] = z;
    m
}

pub fn fixed(t: &FixedTransform) -> Mat4 {
    let mut m = identity();
    for i in 0..3 {
        m[i][..3].copy_from_slice(&t.rotation[i]);
        m[i][3] = t.translation[i];
    }
    m
}

/// One DH row as a plain matrix product.
pub fn row_matrix(conv: Convention, row: &DhRow, q: &[f64]) -> Mat4 {
    let (al, a, th, d) = (
        row.alpha.eval(q),
        row.a.eval(q),
        row.theta.eval(q),
        row.d.eval(q),
    );
    match conv {
        Convention::Modified => mul(
            &mul(&mul(&rot_x(al), &trans(a, 0.0)), &rot_z(th)),
            &trans(0.0, d),
        ),
        Convention::Standard => mul(
            &mul(&mul(&rot_z(th), &trans(0.0, d)), &trans(a, 0.0)),
            &rot_x(al),
        ),
    }
}

/// base · rows · tool.
pub fn reference_fk(m: &RobotModel, q: &[f64]) -> Mat4 {
    let mut t = m.base.as_ref().map_or_else(identity, fixed);
    for r in &m.rows {
        t = mul(&t, &row_matrix(m.convention, r, q));
    }
    if let Some(tool) = &m.tool {
        t = mul(&t, &fixed(tool));
    }
    t
}

/// Forearm and wrist chains per the `[ik]` docs.
pub fn reference_split(m: &RobotModel, q: &[f64]) -> (Mat4, Mat4) {
    let ik = m.ik.as_ref().expect("[ik]");
    let mut f = m.base.as_ref().map_or_else(identity, fixed);
    for r in &m.rows[..ik.forearm_row] {
        f = mul(&f, &row_matrix(m.convention, r, q));
    }
    let last = &m.rows[ik.forearm_row];
    let mut w = identity();
    if ik.split_theta {
        let (al, a, d) = (last.alpha.eval(q), last.a.eval(q), last.d.eval(q));
        f = mul(&f, &mul(&mul(&rot_x(al), &trans(a, 0.0)), &trans(0.0, d)));
        w = rot_z(last.theta.eval(q));
    } else {
        f = mul(&f, &row_matrix(m.convention, last, q));
    }
    for r in &m.rows[ik.forearm_row + 1..] {
        w = mul(&w, &row_matrix(m.convention, r, q));
    }
    if let Some(tool) = &m.tool {
        w = mul(&w, &fixed(tool));
    }
    (f, w)
}

/// Central-difference geometric Jacobian of [`reference_fk`], column-major 6×n.
pub fn numeric_jacobian(m: &RobotModel, q: &[f64]) -> Vec<f64> {
    let h = 1e-6;
    let t0 = reference_fk(m, q);
    let mut out = Vec::new();
    for j in 0..q.len() {
        let mut qp = q.to_vec();
        let mut qm = q.to_vec();
        qp[j] += h;
        qm[j] -= h;
        let (tp, tm) = (reference_fk(m, &qp), reference_fk(m, &qm));
        let d = |a: usize, b: usize| (tp[a][b] - tm[a][b]) / (2.0 * h);
        let v = [d(0, 3), d(1, 3), d(2, 3)];
        // [w]x = dR/dq R^T
        let mut w = [[0.0; 3]; 3];
        for (a, wa) in w.iter_mut().enumerate() {
            for (b, wab) in wa.iter_mut().enumerate() {
                *wab = (0..3).map(|k| d(a, k) * t0[b][k]).sum();
            }
        }
        out.extend_from_slice(&[v[0], v[1], v[2], w[2][1], w[0][2], w[1][0]]);
    }
    out
}

/// LU determinant of a column-major n×n matrix.
pub fn lu_det(n: usize, a: &[f64]) -> f64 {
    let mut m: Vec<Vec<f64>> = (0..n)
        .map(|r| (0..n).map(|c| a[c * n + r]).collect())
        .collect();
    let mut det = 1.0;
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap();
        if m[p][k] == 0.0 {
            return 0.0;
        }
        if p != k {
            m.swap(p, k);
            det = -det;
        }
        det *= m[k][k];
        for i in k + 1..n {
            let f = m[i][k] / m[k][k];
            for j in k..n {
                m[i][j] -= f * m[k][j];
            }
        }
    }
    det
}

/// xorshift64*: deterministic joint vectors in [-pi, pi] (prismatic joints in [-1, 1]).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.max(1))
    }

    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn joints(&mut self, m: &RobotModel) -> Vec<f64> {
        m.joints
            .iter()
            .map(|j| match j.kind {
                JointKind::Revolute => (2.0 * self.unit() - 1.0) * std::f64::consts::PI,
                JointKind::Prismatic => 2.0 * self.unit() - 1.0,
            })
            .collect()
    }
}
