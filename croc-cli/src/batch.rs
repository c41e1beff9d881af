//! `croc batch`: many scenarios, a progress bar on a terminal, a summary.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use croc_kernel::problem::Status;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use crate::report::status_name;
use crate::run::Runner;
use crate::scenario;

fn scenario_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| format!("{}: {e}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "toml" || x == "json"))
                .collect();
            found.sort();
            files.extend(found);
        } else if p.is_file() {
            files.push(p.clone());
        } else {
            return Err(format!("{}: no such file or folder", p.display()));
        }
    }
    if files.is_empty() {
        return Err("no scenario file (.toml or .json) found".into());
    }
    Ok(files)
}

struct Row {
    file: PathBuf,
    status: Result<(Status, Option<usize>), String>,
    micros: f64,
}

/// Runs every scenario; exit 0 when all could be read (whatever their
/// status), 2 when one was bad input.
pub fn run(paths: &[PathBuf], json: bool) -> ExitCode {
    let files = match scenario_files(paths) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("croc: {e}");
            return ExitCode::from(2);
        }
    };
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(files.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} {wide_msg}") {
        bar.set_style(style);
    }
    let mut runner = Runner::default();
    let mut rows = Vec::new();
    for file in &files {
        bar.set_message(file.display().to_string());
        let started = Instant::now();
        let status = scenario::load(file)
            .and_then(|s| runner.run(&s))
            .map(|o| (o.solution.status, o.winner))
            .map_err(|e| e.to_string());
        rows.push(Row {
            file: file.clone(),
            status,
            micros: started.elapsed().as_secs_f64() * 1e6,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let count = |want: Status| {
        rows.iter()
            .filter(|r| matches!(r.status, Ok((s, _)) if s == want))
            .count()
    };
    let (feasible, infeasible) = (count(Status::Feasible), count(Status::Infeasible));
    let errors = rows.iter().filter(|r| r.status.is_err()).count();
    let other = rows.len() - feasible - infeasible - errors;
    if json {
        let items: Vec<_> = rows
            .iter()
            .map(|r| match &r.status {
                Ok((s, w)) => json!({ "file": r.file, "status": status_name(*s), "winner": w, "time_us": r.micros }),
                Err(e) => json!({ "file": r.file, "status": "error", "error": e, "time_us": r.micros }),
            })
            .collect();
        let summary = json!({ "feasible": feasible, "infeasible": infeasible, "other": other, "errors": errors });
        println!("{}", json!({ "scenarios": items, "summary": summary }));
    } else {
        let width = rows
            .iter()
            .map(|r| short(&r.file).len())
            .max()
            .unwrap_or(8)
            .max(8);
        println!(
            "{:<width$}  {:<16}  {:>8}  {:>10}",
            "scenario", "status", "winner", "time"
        );
        for r in &rows {
            let (status, winner) = match &r.status {
                Ok((s, w)) => (
                    status_name(*s).to_string(),
                    w.map_or("-".to_string(), |w| (w + 1).to_string()),
                ),
                Err(e) => (format!("error: {e}"), "-".into()),
            };
            println!(
                "{:<width$}  {:<16}  {:>8}  {:>8.0} us",
                short(&r.file),
                status,
                winner,
                r.micros
            );
        }
        println!("\n{} scenarios: {feasible} feasible, {infeasible} infeasible, {other} other, {errors} errors", rows.len());
    }
    if errors > 0 {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    }
}

fn short(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}
