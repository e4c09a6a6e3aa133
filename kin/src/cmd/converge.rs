//! `kin converge`: the paper's Fig. 4, CPE per iteration for every branch of the iterative
//! method (as printed: zero-offset start, no Newton tail).

use std::path::PathBuf;

use anyhow::{Result, anyhow};
use kinematics::ik::iterative::{BranchOutcome, BranchTrace};
use kinematics::ik::solver;
use kinematics::ik::wrist::OffsetClass;
use serde_json::json;

use crate::input::{PoseArg, RobotArg};
use crate::output::{pose_json, print_json};
use crate::plot::{ConvergenceData, convergence};

/// Arguments of `kin converge`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub robot: RobotArg,
    #[command(flatten)]
    pub pose: PoseArg,
    /// `--rpy` is in degrees.
    #[arg(long)]
    pub deg: bool,
    /// JSON output: {"robot", "pose", "branches": [{"branch", "offset_class", "cpe" (metres,
    /// per iteration), "iterations", "outcome"}]}.
    #[arg(long)]
    pub json: bool,
    /// Write the log-scale CPE plot (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// A short label of a branch run: arm branch and wrist offset class.
pub fn branch_label(t: &BranchTrace) -> String {
    let class = match t.class {
        OffsetClass::Principal => "principal",
        OffsetClass::Reversed => "reversed",
    };
    format!("arm {} / {class} offset", t.branch)
}

/// The outcome as a stable word (JSON) with details for humans.
pub fn outcome_name(o: &BranchOutcome) -> &'static str {
    match o {
        BranchOutcome::Converged => "converged",
        BranchOutcome::Unreachable { .. } => "unreachable",
        BranchOutcome::Singular { .. } => "singular",
        BranchOutcome::Diverged => "diverged",
        BranchOutcome::Stagnated => "stagnated",
        BranchOutcome::IterationLimit => "iteration-limit",
    }
}

/// The Fig. 4 plot data of a set of traces.
pub fn plot_data(title: String, traces: &[BranchTrace], offset: Option<f64>) -> ConvergenceData {
    ConvergenceData {
        title,
        series: traces
            .iter()
            .filter(|t| !t.cpe.is_empty())
            .map(|t| (branch_label(t), t.cpe.clone()))
            .collect(),
        tolerance: Some(kinematics::ik::iterative::IterativeOptions::paper().tolerance),
        reference: offset.map(|l| (format!("offset L = {:.0} mm", l * 1e3), l)),
    }
}

/// Runs every branch and prints the CPE table.
pub fn run(args: &Args) -> Result<()> {
    let handle = args.robot.resolve()?;
    let robot = handle.get();
    let pose = args.pose.resolve(args.deg)?;
    let traces = solver::converge(robot, &pose).map_err(|e| anyhow!("{e}"))?;
    if let Some(path) = &args.plot {
        let offset = robot.model().parameter("L").filter(|l| *l > 0.0);
        let title = format!("{}: CPE per iteration (paper Fig. 4)", robot.name());
        convergence(path, &plot_data(title, &traces, offset))?;
    }
    if args.json {
        let branches: Vec<_> = traces
            .iter()
            .map(|t| {
                json!({
                    "branch": t.branch,
                    "offset_class": match t.class { OffsetClass::Principal => "principal", OffsetClass::Reversed => "reversed" },
                    "cpe": t.cpe,
                    "iterations": t.iterations(),
                    "outcome": outcome_name(&t.outcome),
                })
            })
            .collect();
        print_json(&json!({"robot": robot.name(), "pose": pose_json(&pose), "branches": branches}));
        return Ok(());
    }
    println!(
        "robot {}: CPE (mm) per iteration N, one row per branch run",
        robot.name()
    );
    let width = traces
        .iter()
        .map(|t| t.cpe.len())
        .max()
        .unwrap_or(0)
        .min(12);
    let head: Vec<String> = (1..=width)
        .map(|n| format!("{:>9}", format!("N={n}")))
        .collect();
    println!("  {:<26} {}  outcome", "branch", head.join(" "));
    for t in &traces {
        let cells: Vec<String> = t
            .cpe
            .iter()
            .take(width)
            .map(|c| format!("{:>9.2e}", c * 1e3))
            .collect();
        let pad = width.saturating_sub(cells.len());
        println!(
            "  {:<26} {}{}  {} after {} iterations",
            branch_label(t),
            cells.join(" "),
            " ".repeat(pad * 10),
            outcome_name(&t.outcome),
            t.iterations()
        );
    }
    if let Some(path) = &args.plot {
        println!("plot written to {}", path.display());
    }
    Ok(())
}
