//! Section 4 of Williams (1999) as tests, through the singularity API (grid, scan, refine,
//! classify), with the run-time interpreter.
//!
//! Reference values come from outside the code under test: the paper's Eq. 15, the closed-form
//! determinants recorded in `../shared/paper/ERRATA.md` (an independent symbolic computation),
//! brute-force loops over the checked `Kinematics::det`, and an independent LU of the
//! Jacobian. Robots are read from `robots/toml/`; joint roles (θ5, θ6, r, φ) come from each
//! model's `[ik]` section, not from hard-coded indices, where the test is about a condition.

mod common;

use std::sync::atomic::AtomicBool;

use common::robot;

use kinematics::model::{ArmSolver, RobotModel, WristSolver};
use kinematics::nalgebra::{DVector, Matrix4};
use kinematics::singularity::{
    AngleUnit, ClassifyOptions, Condition, Grid, Measure, RefineOptions, ScanOptions, ScanResult,
    Shard, bisect_sign_change, classify, known_conditions, minimize_sigma_min, refine_scan, scan,
};
use kinematics::{DhRobot, Kinematics};

fn run(r: &dyn Kinematics, g: &Grid, opts: &ScanOptions) -> ScanResult {
    scan(r, g, opts, &|_| {}, &AtomicBool::new(false)).unwrap_or_else(|e| panic!("{e}"))
}

/// Deterministic uniform numbers (SplitMix64).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn wrist_offset(m: &RobotModel) -> f64 {
    m.parameter("L")
        .expect("DUJ robots define the wrist offset L")
}

/// A closed-form determinant of the joint vector.
type ClosedForm<'a> = dyn Fn(&[f64]) -> f64 + 'a;
/// A closed-form determinant of the joint vector and the wrist offset L.
type ClosedFormL = dyn Fn(&[f64], f64) -> f64;

// ---- ERRATA closed forms (joint order of the TOML files, ERRATA sign convention) ----

/// Eq. 15, Cartesian arm: det J = 4 c5 c6².
fn det_cartesian(q: &[f64]) -> f64 {
    4.0 * q[4].cos() * q[5].cos().powi(2)
}

/// Cylindrical I (h, θ, r, θ4, θ5, θ6): −2 c6 [2 r c5c6 + L (c5²c6² + K2²)], K2 = s4 s6 − c4 s5 c6.
fn det_cyl1(q: &[f64], l: f64) -> f64 {
    let (r, t4, t5, t6) = (q[2], q[3], q[4], q[5]);
    let (c5, c6) = (t5.cos(), t6.cos());
    let k2 = t4.sin() * t6.sin() - t4.cos() * t5.sin() * c6;
    -2.0 * c6 * (2.0 * r * c5 * c6 + l * (c5 * c5 * c6 * c6 + k2 * k2))
}

/// Cylindrical II: −4 r c5 c6².
fn det_cyl2(q: &[f64]) -> f64 {
    -4.0 * q[2] * q[4].cos() * q[5].cos().powi(2)
}

/// Spherical (θ, φ, r, θ4, θ5, θ6): c_φ c6 (L + 2r c5c6)(L c5c6 + 2r).
fn det_spherical(q: &[f64], l: f64) -> f64 {
    let (phi, r, c5, c6) = (q[1], q[2], q[4].cos(), q[5].cos());
    phi.cos() * c6 * (l + 2.0 * r * c5 * c6) * (l * c5 * c6 + 2.0 * r)
}

/// Min |f| over every point of a grid, by brute force.
fn grid_min(g: &Grid, f: impl Fn(&[f64]) -> f64) -> f64 {
    (0..g.len())
        .map(|i| f(&g.point(i).unwrap()).abs())
        .fold(f64::INFINITY, f64::min)
}

// ---- a second determinant implementation: our own LU of the interpreter's Jacobian ----

/// The interpreter with `det_unchecked` replaced by `det` (called with the interpreter and the
/// joint vector); every other method is the interpreter's.
struct WithDet<F>(DhRobot, F);

impl<F: Fn(&DhRobot, &[f64]) -> f64 + Send + Sync> Kinematics for WithDet<F> {
    fn model(&self) -> &RobotModel {
        self.0.model()
    }
    fn fk_unchecked(&self, q: &[f64]) -> Matrix4<f64> {
        self.0.fk_unchecked(q)
    }
    fn jacobian_unchecked(&self, q: &[f64], out: &mut [f64]) {
        self.0.jacobian_unchecked(q, out)
    }
    fn det_unchecked(&self, q: &[f64]) -> f64 {
        (self.1)(&self.0, q)
    }
    fn forearm_unchecked(&self, q: &[f64]) -> Option<Matrix4<f64>> {
        self.0.forearm_unchecked(q)
    }
    fn wrist_unchecked(&self, q: &[f64]) -> Option<Matrix4<f64>> {
        self.0.wrist_unchecked(q)
    }
}

/// Gaussian elimination with partial pivoting on the interpreter's `jacobian_unchecked`
/// (independent of nalgebra's LU): as `WithDet(robot, lu_det)`, stands in for the generated
/// robots in the implementation-agreement test.
fn lu_det(robot: &DhRobot, q: &[f64]) -> f64 {
    let mut a = [0.0; 36];
    robot.jacobian_unchecked(q, &mut a);
    let at = |r: usize, c: usize| c * 6 + r;
    let mut det = 1.0;
    for k in 0..6 {
        let p = (k..6)
            .max_by(|&x, &y| a[at(x, k)].abs().total_cmp(&a[at(y, k)].abs()))
            .unwrap();
        if a[at(p, k)] == 0.0 {
            return 0.0;
        }
        if p != k {
            for c in 0..6 {
                a.swap(at(p, c), at(k, c));
            }
            det = -det;
        }
        det *= a[at(k, k)];
        for r in k + 1..6 {
            let f = a[at(r, k)] / a[at(k, k)];
            for c in k..6 {
                a[at(r, c)] -= f * a[at(k, c)];
            }
        }
    }
    det
}

/// |J v| with the checked Jacobian, computed here (not by the refiner).
fn null_residual(r: &dyn Kinematics, q: &[f64], v: &[f64]) -> f64 {
    let j = r.jacobian(q).unwrap();
    (j * DVector::from_column_slice(v)).norm()
}

// ---------------------------------------------------------------------------------------

/// Eq. 15 (ERRATA convention): det J = 4 c5 c6² for the Cartesian arm, at every point of a grid
/// over the wrist; the scan's minimum and its sign changes follow from the formula.
#[test]
fn eq15_cartesian_det_is_4_c5_c6_squared_over_a_grid() {
    let r = robot("cartesian-duj");
    let g = Grid::parse(
        r.model(),
        "theta4=-180:120:60,theta5=-100:100:20,theta6=-80:80:20",
        "X=0.3,Y=-0.2,Z=0.5",
        AngleUnit::Degrees,
    )
    .unwrap();
    assert_eq!(g.len(), 6 * 11 * 9);
    for i in 0..g.len() {
        let q = g.point(i).unwrap();
        let d = r.det(&q).unwrap();
        assert!(
            (d - det_cartesian(&q)).abs() < 1e-12,
            "q = {q:?}: det {d} vs 4 c5 c6² = {}",
            det_cartesian(&q)
        );
    }
    let res = run(&r, &g, &ScanOptions::default());
    let expected_min = grid_min(&g, det_cartesian);
    assert!((res.min.as_ref().unwrap().value.abs() - expected_min).abs() < 1e-12);
    // c5 changes sign between θ5 = ±80° and ±100°, nowhere else on the grid; c6² never does.
    assert_eq!(res.sign_changes_per_axis, vec![0, 2 * 6 * 9, 0]);
    for b in &res.brackets {
        let (a, z) = (b.lower.q[4].to_degrees(), b.upper.q[4].to_degrees());
        assert!(
            ((a.abs() - 80.0).abs() < 1e-9 && (z.abs() - 100.0).abs() < 1e-9)
                || ((a.abs() - 100.0).abs() < 1e-9 && (z.abs() - 80.0).abs() < 1e-9)
        );
    }
}

/// The ERRATA's closed-form determinants of Cylindrical I, Cylindrical II and the spherical arm
/// (and Eq. 15) at random configurations, including r = 0 and wrist angles beyond ±90°.
#[test]
fn errata_closed_form_determinants_at_random_configurations() {
    let mut rng = Rng(0x5EED_0004);
    let pi = std::f64::consts::PI;
    let cases: [(&str, &ClosedFormL); 4] = [
        ("cartesian-duj", &|q, _| det_cartesian(q)),
        ("cylindrical1-duj", &det_cyl1),
        ("cylindrical2-duj", &|q, _| det_cyl2(q)),
        ("spherical-duj", &det_spherical),
    ];
    for (name, formula) in cases {
        let r = robot(name);
        let l = wrist_offset(r.model());
        assert_eq!(l, 0.041);
        for n in 0..2000 {
            let mut q: Vec<f64> = (0..6).map(|_| rng.range(-pi, pi)).collect();
            // Prismatic joints: metres; r from 0 (every 100th sample exactly 0) to 1.5 m.
            for (j, joint) in r.model().joints.iter().enumerate() {
                if joint.kind == kinematics::model::JointKind::Prismatic {
                    q[j] = rng.range(-1.0, 1.5);
                    if joint.name == "r" {
                        q[j] = if n % 100 == 0 { 0.0 } else { q[j].abs() };
                    }
                }
            }
            let d = r.det(&q).unwrap();
            let f = formula(&q, l);
            assert!(
                (d - f).abs() < 1e-12 * (1.0 + f.abs()),
                "{name} at {q:?}: det {d} vs closed form {f}"
            );
        }
    }
}

/// Interpreter (nalgebra LU of the Jacobian inside `det_unchecked`) and an independent LU give
/// the same scan: same counts, same sign changes, same argmin, values within rounding.
#[test]
fn scans_agree_between_two_determinant_implementations() {
    let interp = robot("spherical-duj");
    let lu = WithDet(robot("spherical-duj"), lu_det);
    // φ steps of 6° from −99° cross both poles without landing on ±90° (where det is rounding
    // noise of either sign).
    let g = Grid::parse(
        interp.model(),
        "phi=-99:99:6,theta5=-50:50:10,theta6=-50:50:10",
        "r=0.4,theta4=20,theta=10",
        AngleUnit::Degrees,
    )
    .unwrap();
    let opts = ScanOptions {
        threshold: 0.01,
        max_listed: 50,
        ..ScanOptions::default()
    };
    let a = run(&interp, &g, &opts);
    let b = run(&lu, &g, &opts);
    assert_eq!(a.points, b.points);
    assert_eq!(a.below_threshold, b.below_threshold);
    assert_eq!(a.sign_changes_per_axis, b.sign_changes_per_axis);
    assert_eq!(a.histogram, b.histogram);
    assert_eq!(a.min.as_ref().unwrap().index, b.min.as_ref().unwrap().index);
    assert_eq!(a.max.as_ref().unwrap().index, b.max.as_ref().unwrap().index);
    let ia: Vec<u64> = a.below.iter().map(|p| p.index).collect();
    let ib: Vec<u64> = b.below.iter().map(|p| p.index).collect();
    assert_eq!(ia, ib);
    for (p, q) in a.below.iter().zip(&b.below) {
        assert!(
            (p.value - q.value).abs() < 1e-14,
            "{} vs {}",
            p.value,
            q.value
        );
    }
    // And both agree with the closed form: c_φ changes sign at ±90°, once per (θ5, θ6) pair
    // for each pole; the other factors keep their sign for |θ5|, |θ6| ≤ 50°.
    assert_eq!(a.sign_changes_per_axis, vec![2 * 11 * 11, 0, 0]);
}

/// Shards merged (after a JSON round trip, in any order) give exactly the single-run result:
/// minimum, maximum, counts, bounded lists and histogram.
#[test]
fn shard_merge_equals_single_run() {
    let r = robot("articulated-duj");
    let g = Grid::parse(
        r.model(),
        "theta2=-4:4:4,theta3=-3:3:1,theta5=-50:50:25,theta6=-50:50:25",
        "theta4=57.8",
        AngleUnit::Degrees,
    )
    .unwrap();
    let base = ScanOptions {
        threshold: 0.02,
        max_listed: 7,
        max_brackets: 5,
        ..ScanOptions::default()
    };
    let single = run(&r, &g, &base);
    assert!(
        single.below_threshold > 7 && single.sign_changes > 5,
        "lists must truncate"
    );
    for n in [1u64, 2, 3, 7, 16] {
        let mut parts: Vec<ScanResult> = (0..n)
            .map(|k| {
                let opts = ScanOptions {
                    shard: Some(Shard::new(k, n).unwrap()),
                    chunk_len: Some(1 + 17 * k),
                    ..base.clone()
                };
                ScanResult::from_json(&run(&r, &g, &opts).to_json()).unwrap()
            })
            .collect();
        assert!(n == 1 || parts.iter().all(|p| !p.is_complete()));
        parts.reverse();
        let merged = ScanResult::merge_all(parts).unwrap();
        assert!(merged.is_complete());
        assert_eq!(merged, single, "{n} shards");
    }
}

/// Refinement recovers θ6 = 90° (a factor c6 of every DUJ determinant) from θ6 = 85° with all
/// joints free, on Cylindrical II and the spherical arm, with a null vector: J v ≈ 0.
#[test]
fn refinement_recovers_theta6_90_from_a_nearby_start() {
    for name in ["cylindrical2-duj", "spherical-duj"] {
        let r = robot(name);
        let ik = r.model().ik.as_ref().unwrap();
        let t6 = ik.wrist_joints[2];
        let mut q = vec![0.3, 0.5, 0.5, 0.4, 0.3, 0.2];
        q[t6] = 85f64.to_radians();
        let s = minimize_sigma_min(&r, &q, &RefineOptions::default()).unwrap();
        assert!(s.converged, "{name}: {s:?}");
        assert!(
            (s.q[t6].abs() - 90f64.to_radians()).abs() < 1e-6,
            "{name}: θ6 = {}°",
            s.q[t6].to_degrees()
        );
        assert!(r.det(&s.q).unwrap().abs() < 1e-12);
        assert!(null_residual(&r, &s.q, &s.null_direction) < 1e-12);
        let norm: f64 = s.null_direction.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-12);
        let c = classify(&r, &s.q, &ClassifyOptions::default()).unwrap();
        assert!(c.known.contains(&Condition::WristC6) && !c.coupled, "{c:?}");
    }
}

/// Cylindrical II is singular at r = 0 (det = −4 r c5 c6²): refinement from r = 1 cm and
/// bisection across r = 0 both find it; Cylindrical I is not singular there (ERRATA).
#[test]
fn refinement_recovers_r_zero_on_cylindrical2() {
    let r = robot("cylindrical2-duj");
    let ri = r.model().ik.as_ref().unwrap().arm_joints[2];
    assert_eq!(r.model().joints[ri].name, "r");
    let q = vec![0.1, 0.2, 0.01, 0.4, 0.3, 0.2];
    let s = minimize_sigma_min(&r, &q, &RefineOptions::default()).unwrap();
    assert!(s.converged);
    assert!(s.q[ri].abs() < 1e-9, "r = {}", s.q[ri]);
    assert!(null_residual(&r, &s.q, &s.null_direction) < 1e-12);
    let c = classify(&r, &s.q, &ClassifyOptions::default()).unwrap();
    assert_eq!(c.known, vec![Condition::RadialZero]);

    let mut qa = q.clone();
    let mut qb = q.clone();
    qa[ri] = -0.01;
    qb[ri] = 0.02;
    let s = bisect_sign_change(&r, &qa, &qb, &RefineOptions::default()).unwrap();
    assert!(s.q[ri].abs() < 1e-15, "r = {}", s.q[ri]);
    assert!(null_residual(&r, &s.q, &s.null_direction) < 1e-12);

    let cyl1 = robot("cylindrical1-duj");
    let mut q0 = q.clone();
    q0[ri] = 0.0;
    let expected = det_cyl1(&q0, wrist_offset(cyl1.model()));
    assert!(expected.abs() > 1e-3);
    assert!((cyl1.det(&q0).unwrap() - expected).abs() < 1e-12);
}

/// Section 4.2: "No determinant was less than 0.2" for the cylindrical arms with θ over 360°
/// and θ5, θ6 over ±50° — on a 30° × 10° × 10° grid here (the full 1° grid is `kin paper
/// --full`). Held fixed: h = 0.5 m, θ4 = 0, and r, which the paper does not state: the claim
/// holds for r = 0.2 m (ERRATA: min ≈ 0.22) and fails for r = 0.1 m.
#[test]
fn paper_cylindrical_claim_no_det_below_0_2_for_r_0_2() {
    let l = 0.041;
    let cases: [(&str, &ClosedForm<'_>); 2] = [
        ("cylindrical1-duj", &|q| det_cyl1(q, l)),
        ("cylindrical2-duj", &|q| det_cyl2(q)),
    ];
    for (name, formula) in cases {
        let r = robot(name);
        let grid = |radius: f64| {
            Grid::parse(
                r.model(),
                "theta=0:330:30,theta5=-50:50:10,theta6=-50:50:10",
                &format!("h=0.5,theta4=0,r={radius}"),
                AngleUnit::Degrees,
            )
            .unwrap()
        };
        let opts = ScanOptions {
            threshold: 0.2,
            ..ScanOptions::default()
        };
        let g = grid(0.2);
        let res = run(&r, &g, &opts);
        let min = res.min.as_ref().unwrap().value.abs();
        assert!((min - grid_min(&g, formula)).abs() < 1e-12, "{name}: {min}");
        assert!(min >= 0.2, "{name}: min |det| = {min}");
        assert_eq!(res.below_threshold, 0);
        assert_eq!(res.sign_changes, 0);
        // θ plays no role (the robot turns rigidly about the base axis): the θ = 0 slice has
        // the same minimum.
        let slice = Grid::parse(
            r.model(),
            "theta5=-50:50:10,theta6=-50:50:10",
            "h=0.5,theta4=0,r=0.2",
            AngleUnit::Degrees,
        )
        .unwrap();
        let smin = run(&r, &slice, &opts).min.unwrap().value.abs();
        assert!((smin - min).abs() < 1e-12);
        // At r = 0.1 m the claim fails.
        let res = run(&r, &grid(0.1), &opts);
        assert!(res.below_threshold > 0 && res.min.unwrap().value.abs() < 0.2);
    }
}

/// The spherical arm: no singularity inside |φ| < 90°, r > 0, |θ5|, |θ6| ≤ 50° (ERRATA: the
/// paper's "many coupled singularities" did not hold up) — the smallest |det| sits at the grid's
/// largest |φ|, toward the pole; crossing φ = 90° changes the sign, and bisection lands on the
/// pole exactly.
#[test]
fn spherical_arm_has_only_the_pole_inside_the_wrist_limits() {
    let r = robot("spherical-duj");
    let l = wrist_offset(r.model());
    let phi = r.model().ik.as_ref().unwrap().arm_joints[1];
    let g = Grid::parse(
        r.model(),
        "phi=-85:85:17,r=0.05:1:0.19,theta4=-180:60:120,theta5=-50:50:50,theta6=-50:50:50",
        "theta=0",
        AngleUnit::Degrees,
    )
    .unwrap();
    let res = run(&r, &g, &ScanOptions::default());
    assert_eq!(res.sign_changes, 0, "{:?}", res.brackets.first());
    assert_eq!(res.below_threshold, 0);
    let min = res.min.as_ref().unwrap();
    assert!((min.value.abs() - grid_min(&g, |q| det_spherical(q, l))).abs() < 1e-12);
    assert!((min.q[phi].to_degrees().abs() - 85.0).abs() < 1e-9);
    // σ_min, not only det, stays away from zero inside.
    let sres = run(
        &r,
        &g,
        &ScanOptions {
            measure: Measure::SigmaMin { length_scale: 1.0 },
            threshold: 1e-3,
            ..ScanOptions::default()
        },
    );
    assert_eq!(sres.below_threshold, 0);
    assert_eq!(sres.sign_changes, 0);

    // Across the pole.
    let g = Grid::parse(
        r.model(),
        "phi=60:120:7,theta5=-50:50:25,theta6=-50:50:25",
        "r=0.5,theta4=30",
        AngleUnit::Degrees,
    )
    .unwrap();
    let res = run(&r, &g, &ScanOptions::default());
    assert_eq!(res.sign_changes_per_axis, vec![5 * 5, 0, 0]);
    let b = &res.brackets[0];
    let s = bisect_sign_change(&r, &b.lower.q, &b.upper.q, &RefineOptions::default()).unwrap();
    assert!((s.q[phi] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert!(null_residual(&r, &s.q, &s.null_direction) < 1e-12);
    let c = classify(&r, &s.q, &ClassifyOptions::default()).unwrap();
    assert_eq!(c.known, vec![Condition::Pole]);

    // The paper's "r = 0 and φ = 0" standard condition: det = L² c5 c6² ≠ 0 there (ERRATA).
    let q = [0.2, 0.0, 0.0, 0.3, 0.4, 0.5];
    let d = r.det(&q).unwrap();
    assert!((d - l * l * 0.4f64.cos() * 0.5f64.cos().powi(2)).abs() < 1e-15);
    assert!(d.abs() > 1e-4);
}

/// The ERRATA's articulated coupled singularity, q = (0, 0.068027, −0.018583, 1.008142,
/// 0.666786, 0.638558) rad, |det| ≈ 3e-16 (for the unrounded vector; printed to 6 decimals
/// the determinant is at the 1e-7 level). Refinement from the printed vector stays within the
/// rounding; from a perturbed start it reaches a nearby singular point that no known condition
/// explains — coupled, just off the arm's elbow surface (θ3 ≈ −1.07°).
#[test]
fn articulated_errata_coupled_singularity() {
    let r = robot("articulated-duj");
    let printed = [0.0, 0.068027, -0.018583, 1.008142, 0.666786, 0.638558];
    let d = r.det(&printed).unwrap();
    assert!(d.abs() < 1e-6, "det at the printed vector: {d}");
    let dist = |a: &[f64], b: &[f64]| -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let opts = RefineOptions::default();
    let s = minimize_sigma_min(&r, &printed, &opts).unwrap();
    assert!(s.converged && r.det(&s.q).unwrap().abs() < 1e-14);
    // Half a unit in the 6th decimal, in 6 coordinates.
    assert!(dist(&s.q, &printed) < 0.5e-6 * 6f64.sqrt(), "{:?}", s.q);

    let start: Vec<f64> = printed
        .iter()
        .zip([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
        .map(|(x, s)| x + 2e-3 * s)
        .collect();
    let s = minimize_sigma_min(&r, &start, &opts).unwrap();
    assert!(s.converged, "{s:?}");
    assert!(r.det(&s.q).unwrap().abs() < 1e-14);
    assert!(dist(&s.q, &printed) < 0.01);
    assert!(null_residual(&r, &s.q, &s.null_direction) < 1e-12);
    let c = classify(&r, &s.q, &ClassifyOptions::default()).unwrap();
    assert!(c.coupled, "{c:?}");
    assert_eq!(c.nearest, Some(Condition::Elbow));
    let elbow = c
        .checks
        .iter()
        .find(|k| k.condition == Condition::Elbow)
        .unwrap();
    // The elbow residual is |θ3| for Table A.6 (independent check of the geometry).
    assert!((elbow.residual - s.q[2].abs()).abs() < 1e-9);
    assert!(elbow.residual > 0.01);

    // The same surface found by a scan along θ3 through the example (others fixed) and
    // refined from its sign-change bracket.
    let g = Grid::builder(r.model())
        .defaults(&printed)
        .parse_vary("theta3=-2:0:0.1", AngleUnit::Degrees)
        .unwrap()
        .build()
        .unwrap();
    let res = run(&r, &g, &ScanOptions::default());
    assert_eq!(res.sign_changes, 1);
    let found = refine_scan(&r, &res, &opts, 10).unwrap();
    let s = &found[0];
    assert!(r.det(&s.q).unwrap().abs() < 1e-14);
    assert!((s.q[2] - printed[2]).abs() < 1e-5, "θ3 = {}", s.q[2]);
    assert!(
        classify(&r, &s.q, &ClassifyOptions::default())
            .unwrap()
            .coupled
    );
}

/// Data-driven over every DUJ robot file: the ERRATA's "every determinant has the factor c6",
/// with θ6 located through the model's `[ik]` section, and the classifier names it.
#[test]
fn every_duj_robot_is_singular_at_theta6_90() {
    let dir = format!("{}/../robots/toml", env!("CARGO_MANIFEST_DIR"));
    let mut rng = Rng(0xC6);
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let r = DhRobot::from_path(&path).unwrap();
        let Some(ik) = r.model().ik.as_ref() else {
            continue;
        };
        if ik.wrist != WristSolver::Duj || r.dof() != 6 || wrist_offset(r.model()) == 0.0 {
            continue;
        }
        seen += 1;
        assert!(known_conditions(r.model()).contains(&Condition::WristC6));
        let t6 = ik.wrist_joints[2];
        for k in 0..50 {
            let mut q: Vec<f64> = (0..6).map(|_| rng.range(-1.5, 1.5)).collect();
            q[t6] = if k % 2 == 0 { 1.0 } else { -1.0 } * std::f64::consts::FRAC_PI_2;
            let d = r.det(&q).unwrap();
            assert!(d.abs() < 1e-13, "{}: det {d} at {q:?}", r.name());
            let c = classify(&r, &q, &ClassifyOptions::default()).unwrap();
            assert!(c.known.contains(&Condition::WristC6), "{}: {c:?}", r.name());
        }
    }
    assert_eq!(
        seen, 5,
        "the five paper arms (duj-wrist alone has 3 joints)"
    );
}

/// The conditions come from the model's `[ik]` section.
#[test]
fn known_conditions_follow_the_arm_and_wrist_types() {
    for (name, arm) in [
        ("cartesian-duj", ArmSolver::Cartesian),
        ("cylindrical1-duj", ArmSolver::Cylindrical1),
        ("cylindrical2-duj", ArmSolver::Cylindrical2),
        ("spherical-duj", ArmSolver::Spherical),
        ("articulated-duj", ArmSolver::Articulated),
    ] {
        let r = robot(name);
        assert_eq!(r.model().ik.as_ref().unwrap().arm, arm);
        let k = known_conditions(r.model());
        assert!(k.contains(&Condition::WristC6) && k.contains(&Condition::WristC5));
        let has = |c| k.contains(&c);
        match arm {
            ArmSolver::Cartesian => assert_eq!(k.len(), 2),
            ArmSolver::Cylindrical1 | ArmSolver::Cylindrical2 => {
                assert!(has(Condition::RadialZero) && k.len() == 3)
            }
            ArmSolver::Spherical => {
                assert!(has(Condition::RadialZero) && has(Condition::Pole) && k.len() == 4)
            }
            _ => assert!(has(Condition::Elbow) && has(Condition::Shoulder) && k.len() == 4),
        }
    }
    // PUMA: spherical wrist; the elbow/shoulder geometry holds at its own singularities.
    let puma = robot("puma560");
    let k = known_conditions(puma.model());
    assert!(k.contains(&Condition::WristAligned) && k.contains(&Condition::Shoulder));
    let q = [0.3, -0.4, 0.2, 0.5, 0.0, 0.7]; // θ5 = 0: axes 4 and 6 aligned
    assert!(puma.det(&q).unwrap().abs() < 1e-12);
    let c = classify(&puma, &q, &ClassifyOptions::default()).unwrap();
    assert!(c.known.contains(&Condition::WristAligned), "{c:?}");
}

/// The ERRATA's Cylindrical II closed-form determinant as a `WithDet` determinant (a few tens
/// of nanoseconds, like generated code): isolates the scan's own per-point overhead in the
/// timing test below.
fn closed_form_cyl2_det(_: &DhRobot, q: &[f64]) -> f64 {
    det_cyl2(q)
}

/// Timing of the paper's cylindrical grid (360 × 101 × 101 ≈ 3.7 M determinants) with the
/// interpreter, reported not asserted. Run with
/// `cargo test --release -p kinematics --test singularity -- --ignored --nocapture`.
#[test]
#[ignore]
fn timing_paper_cylindrical_grid_interpreter() {
    for name in ["cylindrical1-duj", "cylindrical2-duj"] {
        let r = robot(name);
        let g = Grid::parse(
            r.model(),
            "theta=0:359:1,theta5=-50:50:1,theta6=-50:50:1",
            "h=0.5,r=0.2,theta4=0",
            AngleUnit::Degrees,
        )
        .unwrap();
        let dynr: &dyn Kinematics = &r;
        let t = std::time::Instant::now();
        let res = run(dynr, &g, &ScanOptions::default());
        let dt = t.elapsed().as_secs_f64();
        println!(
            "{name}: {} points in {dt:.3} s on {} threads ({:.2} M det/s), min |det| = {:.4}, sign changes {}",
            res.points,
            rayon::current_num_threads(),
            res.points as f64 / dt / 1e6,
            res.min.unwrap().value.abs(),
            res.sign_changes
        );
        let t = std::time::Instant::now();
        let mut acc = 0.0;
        let mut q = vec![0.0; 6];
        for i in 0..g.len() {
            g.point_into(i, &mut q);
            acc += r.det_unchecked(&q);
        }
        let dt1 = t.elapsed().as_secs_f64();
        println!("  plain serial loop of det_unchecked: {dt1:.3} s (checksum {acc:.3})");
    }
    let fast = WithDet(robot("cylindrical2-duj"), closed_form_cyl2_det);
    let g = Grid::parse(
        fast.model(),
        "theta=0:359:1,theta5=-50:50:1,theta6=-50:50:1",
        "h=0.5,r=0.2,theta4=0",
        AngleUnit::Degrees,
    )
    .unwrap();
    let dynr: &dyn Kinematics = &fast;
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let res = run(dynr, &g, &ScanOptions::default());
        println!(
            "closed-form cyl2 det through the scan: {} points in {:.3} s (min |det| {:.4})",
            res.points,
            t.elapsed().as_secs_f64(),
            res.min.unwrap().value.abs()
        );
    }
}
