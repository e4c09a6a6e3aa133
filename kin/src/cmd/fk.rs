//! `kin fk`: forward kinematics.

use anyhow::{Result, anyhow};
use kinematics::nalgebra::DMatrix;
use serde_json::json;

use crate::input::{RobotArg, parse_joints};
use crate::output::{pose_json, print_json, print_matrix};

/// Arguments of `kin fk`.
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
    /// JSON output: {"robot", "joints" (radians/metres), "pose" (4x4 rows)}.
    #[arg(long)]
    pub json: bool,
}

/// Prints `T_base_last`.
pub fn run(args: &Args) -> Result<()> {
    let handle = args.robot.resolve()?;
    let robot = handle.get();
    let q = parse_joints(&args.joints, robot, args.deg)?;
    let t = robot.fk(&q).map_err(|e| anyhow!("{e}"))?;
    if args.json {
        print_json(&json!({"robot": robot.name(), "joints": q, "pose": pose_json(&t)}));
    } else {
        let source = if handle.is_generated() {
            "generated"
        } else {
            "interpreter"
        };
        println!("robot {} ({source}), joints {:?}", robot.name(), q);
        println!("pose T_base_last (metres):");
        print_matrix(&DMatrix::from_iterator(4, 4, t.iter().copied()), "  ");
    }
    Ok(())
}
