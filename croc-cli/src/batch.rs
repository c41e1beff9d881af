//! `croc batch`: many scenarios on every core, a progress bar on a
//! terminal, a summary.

#[cfg(feature = "command")]
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
#[cfg(feature = "command")]
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use croc_kernel::problem::Status;
#[cfg(feature = "command")]
use indicatif::{ProgressBar, ProgressStyle};
#[cfg(feature = "command")]
use serde_json::json;

use crate::run::Runner;
use crate::scenario;

/// The scenario files of `paths`: each folder's .toml and .json files
/// (sorted), each file given, `-` for standard input (once).
#[cfg(feature = "command")]
pub(crate) fn scenario_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for p in paths {
        if p == Path::new("-") {
            // A scenario piped in, as `croc solve -` reads it (once: a
            // second `-` would find the input spent).
            if files.iter().any(|f: &PathBuf| f == p) {
                return Err("`-` (standard input) given twice".into());
            }
            files.push(p.clone());
        } else if p.is_dir() {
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

/// One scenario's answer in a batch.
pub struct Row {
    /// The scenario file.
    pub file: PathBuf,
    /// Its status and winning duration combination, or why it could not run.
    pub status: Result<(Status, Option<usize>), String>,
    /// Time to read and solve it, in microseconds.
    pub micros: f64,
    /// The whole answer as `croc solve --json` prints it (curves
    /// included), when asked for.
    pub result: Option<serde_json::Value>,
}

/// Stack of each worker: the kernel's workspaces are built by value before
/// they are boxed (see `main`).
pub const WORKER_STACK: usize = 64 << 20;

/// Solves every scenario file on `threads` workers (each with its own
/// workspaces and cone cache), the answers in the order of `files`.
/// Scenarios are handed out one at a time, so a slow one does not hold
/// back a worker's share. `done` is called after each. With `results`,
/// each row keeps the whole answer ([`Row::result`]).
pub fn solve_all(
    files: &[PathBuf],
    threads: usize,
    results: bool,
    done: &(dyn Fn(&Path) + Sync),
) -> Vec<Row> {
    let rows = on_workers(files, threads, |runner, file| {
        let started = Instant::now();
        let answer = scenario::load(file).and_then(|s| runner.run(&s).map(|o| (s, o)));
        let micros = started.elapsed().as_secs_f64() * 1e6;
        let result = match &answer {
            Ok((s, o)) if results => Some(crate::report::json(s, o)),
            _ => None,
        };
        let status = answer
            .map(|(_, o)| (o.solution.status, o.winner))
            .map_err(|e| e.to_string());
        done(file);
        Row {
            file: file.clone(),
            status,
            micros,
            result,
        }
    });
    rows.into_iter()
        .zip(files)
        .map(|(row, file)| {
            row.unwrap_or_else(|| Row {
                file: file.clone(),
                status: Err("internal error: its worker did not finish".into()),
                micros: 0.0,
                result: None,
            })
        })
        .collect()
}

/// `job` on every item, on `threads` workers, each with its own [`Runner`]
/// (built on the worker, whose stack is large enough for the kernel's
/// workspaces), the answers in the order of `items`. Items are handed out
/// one at a time. `None` for an item whose worker could not start or
/// stopped.
pub fn on_workers<T, R, J>(items: &[T], threads: usize, job: J) -> Vec<Option<R>>
where
    T: Sync,
    R: Send,
    J: Fn(&mut Runner, &T) -> R + Sync,
{
    let next = AtomicUsize::new(0);
    let threads = threads.clamp(1, items.len().max(1));
    let work = || {
        let mut runner = Runner::default();
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(item) = items.get(i) else { break };
            done.push((i, job(&mut runner, item)));
        }
        done
    };
    let mut out: Vec<Option<R>> = (0..items.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                std::thread::Builder::new()
                    .stack_size(WORKER_STACK)
                    .spawn_scoped(scope, work)
            })
            .collect();
        for worker in workers {
            // A worker that could not start or stopped leaves its items None.
            if let Ok(Ok(done)) = worker.map(|w| w.join()) {
                for (i, r) in done {
                    if let Some(slot) = out.get_mut(i) {
                        *slot = Some(r);
                    }
                }
            }
        }
    });
    out
}

/// The cores this machine offers (1 if it cannot tell), asked once: on
/// Linux the answer reads the cgroup's quota from files, which costs more
/// than a small solve.
pub fn cores() -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// Runs every scenario on `threads` workers; exit 0 when all could be read
/// (whatever their status), 2 when one was bad input. With `results` (and
/// `json`), each item carries its whole answer as `result`.
#[cfg(feature = "command")]
pub fn run(paths: &[PathBuf], json: bool, results: bool, threads: usize) -> ExitCode {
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
    let rows = solve_all(&files, threads, json && results, &|file| {
        bar.set_message(file.display().to_string());
        bar.inc(1);
    });
    bar.finish_and_clear();
    let count = |want: Status| {
        rows.iter()
            .filter(|r| matches!(r.status, Ok((s, _)) if s == want))
            .count()
    };
    let mut out = String::new();
    let (feasible, infeasible) = (count(Status::Feasible), count(Status::Infeasible));
    let errors = rows.iter().filter(|r| r.status.is_err()).count();
    let other = rows.len() - feasible - infeasible - errors;
    if json {
        let items: Vec<_> = rows
            .iter()
            .map(|r| match &r.status {
                Ok((s, w)) => {
                    let mut item = json!({ "file": r.file, "status": s.name(), "winner": w, "time_us": r.micros });
                    if let Some(result) = &r.result {
                        item["result"] = result.clone();
                    }
                    item
                }
                Err(e) => {
                    json!({ "file": r.file, "status": "error", "error": e, "time_us": r.micros })
                }
            })
            .collect();
        let summary = json!({ "feasible": feasible, "infeasible": infeasible, "other": other, "errors": errors });
        out += &format!("{}\n", json!({ "scenarios": items, "summary": summary }));
    } else {
        let width = rows
            .iter()
            .map(|r| short(&r.file).len())
            .max()
            .unwrap_or(8)
            .max(8);
        out += &format!(
            "{:<width$}  {:<16}  {:>8}  {:>10}\n",
            "scenario", "status", "winner", "time"
        );
        // An error's message goes below the table, so that its row keeps
        // the columns.
        let mut messages = String::new();
        for r in &rows {
            let (status, winner) = match &r.status {
                Ok((s, w)) => (
                    s.name().to_string(),
                    // The JSON's index into problem.durations.
                    w.map_or("-".to_string(), |w| w.to_string()),
                ),
                Err(e) => {
                    messages += &format!("{}: {e}\n", short(&r.file));
                    ("error".to_string(), "-".into())
                }
            };
            out += &format!(
                "{:<width$}  {:<16}  {:>8}  {:>8.0} us\n",
                short(&r.file),
                status,
                winner,
                r.micros
            );
        }
        if !messages.is_empty() {
            out += &format!("\nerrors:\n{messages}");
        }
        out += &format!("\n{} scenarios: {feasible} feasible, {infeasible} infeasible, {other} other, {errors} errors\n", rows.len());
    }
    let code = if errors > 0 {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    };
    crate::output::print(&out, code)
}

#[cfg(feature = "command")]
fn short(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}
