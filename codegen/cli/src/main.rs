//! `croc-codegen`: the derivation-to-Rust toolchain made visible.
//!
//! ```text
//! croc-codegen regenerate      rerun the sympy derivation (pinned sympy), rewrite
//!                              croc-kernel/curves.json, then summarise it
//! croc-codegen check           fail with a diff if the committed output is stale
//! croc-codegen summary         what the committed output holds, with op counts
//! croc-codegen expand NAME     the Rust generated for one variant
//! ```

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use croc_codegen::model::FunctionKind;
use croc_codegen::{emit, load, python, Derivation};

#[derive(Parser)]
#[command(name = "croc-codegen", about = "CROC derivation-to-Rust toolchain")]
struct Cli {
    #[command(subcommand)]
    command: Option<Cmd>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Rerun the derivation with the pinned sympy and rewrite its committed output.
    Regenerate,
    /// Regenerate into a temporary place and fail with a diff if the committed output is stale.
    Check,
    /// Summarise the committed derivation output (default).
    Summary,
    /// Pretty-print the Rust generated for one variant.
    Expand {
        /// Variant name, e.g. c0_dc0_ddc0_ddc1_dc1_c1.
        variant: String,
    },
}

fn main() -> ExitCode {
    match run(Cli::parse().command.unwrap_or(Cmd::Summary)) {
        Ok(code) => code,
        Err(message) => {
            eprintln!("croc-codegen: {message}");
            ExitCode::from(2)
        }
    }
}

fn committed() -> Result<Derivation, String> {
    let path = python::curves_path();
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    load(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn derivation(args: &[&str]) -> Result<bool, String> {
    eprintln!(
        "running derivation/derivate.py {} (pinned sympy, first run provisions it)...",
        args.join(" ")
    );
    let status = python::derivation_command(args)
        .map_err(|e| e.to_string())?
        .status()
        .map_err(|e| e.to_string())?;
    Ok(status.success())
}

fn run(cmd: Cmd) -> Result<ExitCode, String> {
    match cmd {
        Cmd::Regenerate => {
            if !derivation(&[])? {
                return Err("the derivation failed; the committed output is unchanged".into());
            }
            summary(&committed()?);
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Check => Ok(if derivation(&["--check"])? {
            ExitCode::SUCCESS
        } else {
            ExitCode::FAILURE
        }),
        Cmd::Summary => {
            summary(&committed()?);
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Expand { variant } => {
            print!("{}", emit::expand_variant(&committed()?, &variant)?);
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn summary(d: &Derivation) {
    println!(
        "{} variants in croc-kernel/curves.json (sympy {}), expanded into croc-kernel by croc-macros:",
        d.variants.len(),
        d.sympy
    );
    println!();
    print!("{:<28} {:>2} {:>5} {:>3}", "variant", "n", "free", "w");
    for kind in FunctionKind::ALL {
        print!(" {:>18}", kind.name());
    }
    println!();
    for v in &d.variants {
        let free = if v.free_index == v.degree {
            "end".to_string()
        } else {
            format!("P{}", v.free_index)
        };
        print!(
            "{:<28} {:>2} {:>5} {:>3}",
            v.name, v.degree, free, v.wrench_degree
        );
        let angular = v.angular.as_ref();
        let ops = [
            Some(v.control_points.op_count()),
            Some(v.wrench_points.op_count()),
            Some(v.wrench_polynomial.op_count()),
            Some(v.curve_polynomial.op_count()),
            Some(v.acceleration_cost.op_count()),
            angular.map(|a| a.points.op_count()),
            angular.map(|a| a.rate_points.op_count()),
            angular.map(|a| a.cost.op_count()),
        ];
        for o in ops {
            match o {
                Some(o) => print!(" {:>14} ops", o.total()),
                None => print!(" {:>18}", "-"),
            }
        }
        println!();
    }
    println!();
    println!(
        "`cargo run -p croc-codegen-cli -- expand NAME` prints the Rust generated for one variant."
    );
}
