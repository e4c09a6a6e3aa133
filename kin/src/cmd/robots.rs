//! `kin robots`: the built-in robots.

use anyhow::Result;
use serde_json::json;

/// Arguments of `kin robots`.
#[derive(clap::Args)]
pub struct Args {
    /// JSON output: `[{"name", "dof", "description", "joints"}]`.
    #[arg(long)]
    pub json: bool,
}

/// Lists every built-in robot.
pub fn run(args: &Args) -> Result<()> {
    if args.json {
        let list: Vec<_> = robots::BUILTIN
            .iter()
            .map(|b| {
                let m = b.generated.model();
                json!({
                    "name": b.name,
                    "dof": m.dof(),
                    "description": m.description,
                    "joints": m.joints.iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
                })
            })
            .collect();
        crate::output::print_json(&serde_json::Value::from(list));
        return Ok(());
    }
    let width = robots::names().map(str::len).max().unwrap_or(0);
    println!("{:<width$}  DOF  description", "name");
    for b in robots::BUILTIN {
        println!(
            "{:<width$}  {:>3}  {}",
            b.name,
            b.generated.dof(),
            b.description()
        );
    }
    Ok(())
}
