//! The general 6R elimination done at compile time by `#[derive(Robot)]` agrees with the
//! interpreter's, done at load time (`General6r::for_model`, what `DhRobot` uses), on the
//! FANUC CRX-10iA (built-in, special geometry) and on a generic 6R arm
//! (`data/general6r-random.toml`):
//!
//! - the generated left-side matrices equal the interpreter's to rounding;
//! - the generated right-side coefficients equal the interpreter's bit for bit (both run the
//!   operations of `RightProgram` in the same order: the interpreter from data, the generated
//!   code with the coefficients as literals), and both equal the direct 9-point grid
//!   evaluation of the right side (`Chain::right_side`, an independent computation that uses
//!   neither the map `K` nor generated code) to rounding, on 200 poses, for every variant;
//! - the two solvers therefore return identical answers (solutions, completeness statement)
//!   on 100 poses, and every solution reproduces the pose.

use kinematics::Kinematics;
use kinematics::ik::general6r::General6r;
use kinematics::schema::general6r::{Prepared6r, mv, transpose};
use kinematics::{DhRobot, Robot};
use kinematics_tests::rng;
use rand::Rng;
use std::f64::consts::PI;

/// A generic 6R arm (no closed form): the derive generates its elimination.
#[derive(Robot)]
#[robot(path = "data/general6r-random.toml")]
pub struct GeneralRandom;

fn cases() -> Vec<(&'static str, &'static dyn Kinematics, DhRobot)> {
    let random = DhRobot::from_toml(GeneralRandom::TOML_SOURCE, "data/general6r-random.toml")
        .expect("valid robot file");
    let crx = DhRobot::from_model(robots::FanucCrx10ia.model().clone());
    vec![
        ("general6r-random", &GeneralRandom, random),
        ("fanuc-crx10ia", &robots::FanucCrx10ia, crx),
    ]
}

fn random_pose(solver: &General6r, rng: &mut rand::rngs::StdRng) -> ([[f64; 3]; 3], [f64; 3]) {
    let u: [f64; 6] = std::array::from_fn(|_| rng.random_range(-PI..PI));
    solver.fk(&u)
}

#[test]
fn the_generated_solver_is_used_and_the_robot_has_no_closed_form() {
    for (name, generated, interpreted) in cases() {
        let g = generated.general6r().expect("generated general 6R solver");
        let i = interpreted
            .general6r()
            .expect("interpreter's general 6R solver");
        assert!(g.is_generated(), "{name}");
        assert!(!i.is_generated(), "{name}");
        assert!(generated.geometric_plan().is_none(), "{name}");
    }
}

#[test]
fn left_sides_agree_to_rounding() {
    for (name, generated, interpreted) in cases() {
        let g = generated.general6r().unwrap();
        let i = interpreted.general6r().unwrap();
        for k in 0..6 {
            let (lg, li) = (g.left_side(k).unwrap(), i.left_side(k).unwrap());
            for (a, b) in lg
                .iter()
                .flatten()
                .flatten()
                .zip(li.iter().flatten().flatten())
            {
                assert!(
                    (a - b).abs() <= 1e-15 * (1.0 + b.abs()),
                    "{name} variant {k}: {a} {b}"
                );
            }
        }
        assert!(g.left_side(6).is_none());
    }
}

#[test]
fn right_sides_agree_with_the_interpreter_and_the_grid_evaluation() {
    for (name, generated, interpreted) in cases() {
        let g = generated.general6r().unwrap();
        let i = interpreted.general6r().unwrap();
        let prepared = Prepared6r::for_model(interpreted.model()).expect("general 6R robot");
        let mut rng = rng(0x6e8b);
        let mut worst = 0.0f64;
        for _ in 0..200 {
            let (r, p) = random_pose(i, &mut rng);
            for (k, variant) in prepared.variants.iter().enumerate() {
                let yg = g.right_side(k, &r, &p).unwrap();
                let yi = i.right_side(k, &r, &p).unwrap();
                assert_eq!(
                    yg, yi,
                    "{name} variant {k}: generated and interpreted Y differ"
                );
                // The variant's own target: scaled, and T⁻¹ for the reversed chain.
                let ps = p.map(|v| v / prepared.scale);
                let (rv, pv) = if variant.reversed {
                    let rt = transpose(&r);
                    let pinv = mv(&rt, &ps).map(|v| -v);
                    (rt, pinv)
                } else {
                    (r, ps)
                };
                let (_, pr, z) = variant.chain.reduce_pose(&rv, &pv);
                let grid = variant.chain.right_side(&pr, &z);
                for e in 0..14 {
                    for col in 0..9 {
                        let (a, b, c) = (yg[e][col], yi[e][col], grid[e][col]);
                        let d = (a - c).abs().max((b - c).abs()) / (1.0 + c.abs());
                        worst = worst.max(d);
                        assert!(d < 1e-12, "{name} variant {k} Y[{e}][{col}]: {a} {b} {c}");
                    }
                }
            }
        }
        eprintln!("{name}: largest relative difference of Y {worst:.1e}");
    }
}

#[test]
fn solution_sets_agree() {
    for (name, generated, interpreted) in cases() {
        let g = generated.general6r().unwrap();
        let i = interpreted.general6r().unwrap();
        let mut rng = rng(0x5e75);
        let (mut total, mut certified) = (0, 0);
        for _ in 0..100 {
            let (r, p) = random_pose(i, &mut rng);
            let ag = g.solve(&r, &p);
            let ai = i.solve(&r, &p);
            assert_eq!(ag, ai, "{name}: generated and interpreted answers differ");
            for s in &ag.solutions {
                let (rs, ps) = g.fk(s);
                for a in 0..3 {
                    assert!((ps[a] - p[a]).abs() < 1e-9, "{name}: position");
                    for b in 0..3 {
                        assert!((rs[a][b] - r[a][b]).abs() < 1e-9, "{name}: rotation");
                    }
                }
            }
            total += ag.solutions.len();
            certified += usize::from(ag.certified);
        }
        eprintln!("{name}: 100 poses, {total} solutions, {certified} certified");
        // The generic arm is certified on every pose (measured: 100/100).
        if name == "general6r-random" {
            assert_eq!(certified, 100, "{name}");
        }
    }
}
