//! `kin jacobian`: the geometric Jacobian and its determinant.

use anyhow::{Result, anyhow};
use kinematics::nalgebra::DMatrix;
use serde_json::json;

use crate::input::{RobotArg, parse_joints};
use crate::output::{matrix_json, number_or_null, print_json, print_matrix};

/// Arguments of `kin jacobian`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub robot: RobotArg,
    /// Joint values q1,...,qn in declaration order (radians / metres; see --deg).
    #[arg(long, short = 'q', allow_hyphen_values = true)]
    pub joints: String,
    /// Revolute joint values are in degrees (prismatic stay in metres).
    #[arg(long)]
    pub deg: bool,
    /// JSON output: {"robot", "joints", "jacobian" (6 rows of n), "det" (number or null)}.
    #[arg(long)]
    pub json: bool,
}

/// Prints the 6×n Jacobian (rows vx vy vz wx wy wz) and, for 6 joints, its determinant.
pub fn run(args: &Args) -> Result<()> {
    let handle = args.robot.resolve()?;
    let robot = handle.get();
    let q = parse_joints(&args.joints, robot, args.deg)?;
    let j = robot.jacobian(&q).map_err(|e| anyhow!("{e}"))?;
    let j = DMatrix::from_column_slice(6, q.len(), j.as_slice());
    let det = robot.det(&q).ok();
    if args.json {
        print_json(&json!({
            "robot": robot.name(),
            "joints": q,
            "jacobian": matrix_json(&j),
            "det": number_or_null(det),
        }));
    } else {
        let source = if handle.is_generated() {
            "generated"
        } else {
            "interpreter"
        };
        println!("robot {} ({source}), joints {:?}", robot.name(), q);
        println!("Jacobian (rows vx vy vz [m/s per unit rate], wx wy wz [rad/s]; base frame):");
        print_matrix(&j, "  ");
        match det {
            Some(d) => println!("det J = {d:.12e}"),
            None => println!("det J: undefined ({} joints, not square)", q.len()),
        }
    }
    Ok(())
}
