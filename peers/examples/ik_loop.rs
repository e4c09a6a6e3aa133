//! One solver over 1,024 seeded poses, repeated: a fixed workload for instruction counting
//! (`valgrind --tool=callgrind`), which the machine's load does not disturb.
//!
//! `cargo run --release -p peers --features peers --example ik_loop -- <solver> [reps]` with
//! solver one of `puma-ours`, `puma-ikgeo`, `opw-ours`, `opw-ikgeo`, `opw-rsopw`, `ur-ours`,
//! `ur-ikgeo`, `puma-dh`, `opw-dh`, `ur-dh` (the interpreter's prepared plan,
//! `DhRobot::ik_all`), `puma-interp`, `ur-interp` (the interpreter through `solve_all_with`).

use std::f64::consts::PI;
use std::hint::black_box;

use ik_geo::inverse_kinematics::{spherical_two_parallel, three_parallel_two_intersecting};
use kinematics::Kinematics;
use kinematics::nalgebra::Matrix4;
use peers::convert::{ik_geo_kinematics, ik_geo_target, opw_parameters, opw_pose};
use peers::{KR6_R700_OPW, OpwKr6R700};
use rand::{Rng, SeedableRng};
use rs_opw_kinematics::kinematic_traits::Kinematics as _;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;

fn poses(robot: &dyn Kinematics) -> Vec<Matrix4<f64>> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(0x9ee7);
    (0..1024)
        .map(|_| {
            let q: [f64; 6] = std::array::from_fn(|_| rng.random_range(-PI..PI));
            robot.fk(&q).unwrap()
        })
        .collect()
}

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "puma-ours".into());
    let reps: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10);
    let robot: &dyn Kinematics = match which.split('-').next() {
        Some("puma") => &robots::Puma560,
        Some("opw") => &OpwKr6R700,
        _ => &robots::Ur5e,
    };
    let poses = poses(robot);
    let form = robot.geometric_plan().expect("plan").form;
    let kin = ik_geo_kinematics(&form);
    let geo: Vec<_> = poses.iter().map(|p| ik_geo_target(&form, p)).collect();
    let opw = OPWKinematics::new(opw_parameters(KR6_R700_OPW));
    let opw_poses: Vec<_> = poses.iter().map(opw_pose).collect();
    let interpreted = kinematics::DhRobot::from_model(robot.model().clone());
    let per_turn = kinematics::ik::solver::SolveOptions {
        representatives: kinematics::ik::limits::Representatives::OnePerTurn,
        ..Default::default()
    };
    let mut total = 0usize;
    for _ in 0..reps {
        for (i, p) in poses.iter().enumerate() {
            total += match which.as_str() {
                "puma-ours" => puma_ours(p),
                "opw-ours" => opw_ours(p),
                "ur-ours" => ur_ours(p),
                "puma-ikgeo" | "opw-ikgeo" => {
                    spherical_two_parallel(&geo[i].0, &geo[i].1, &kin).0.len()
                }
                "ur-ikgeo" => three_parallel_two_intersecting(&geo[i].0, &geo[i].1, &kin)
                    .0
                    .len(),
                "opw-rsopw" => opw.inverse(black_box(&opw_poses[i])).len(),
                "puma-dh" | "opw-dh" | "ur-dh" => {
                    interpreted.ik_all(black_box(p)).map_or(0, |s| s.len())
                }
                "ur-interp" | "puma-interp" => {
                    kinematics::ik::solver::solve_all_with(&interpreted, black_box(p), &per_turn)
                        .map_or(0, |v| v.len())
                }
                other => panic!("unknown solver {other}"),
            };
        }
    }
    println!("{which}: {total} solutions in {reps} x 1024 poses");
}

// One out-of-line function per robot: inlined side by side into `main`, the identical code of
// two robots of one family gets merged into one copy reading the constants through a pointer,
// which the benchmarks (one instantiation per robot) never do.
#[inline(never)]
fn puma_ours(p: &Matrix4<f64>) -> usize {
    robots::Puma560::ik_all(black_box(p)).map_or(0, |s| s.len())
}

#[inline(never)]
fn opw_ours(p: &Matrix4<f64>) -> usize {
    OpwKr6R700::ik_all(black_box(p)).map_or(0, |s| s.len())
}

#[inline(never)]
fn ur_ours(p: &Matrix4<f64>) -> usize {
    robots::Ur5e::ik_all(black_box(p)).map_or(0, |s| s.len())
}
