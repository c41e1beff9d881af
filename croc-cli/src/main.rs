//! `croc`: CROC feasibility from scenario files.
//!
//! ```text
//! croc solve [FILE] [--json]     solve a scenario (the shipped walking step without FILE; `-`: stdin)
//! croc solve FILE --plot OUT.svg  ... and draw it
//! croc plot FILE -o OUT.svg      draw the answer (CoM path over the contacts, c/dc/ddc)
//! croc verify FILE RESULT.json [--curve-only]   check a returned curve against the contacts, independently
//! croc batch DIR|FILES... [--json [--results]] [--threads N]   many scenarios, a summary table
//! croc durations --cover DIR|FILES... [--grid MIN:MAX:STEP] [--most K] [--json]   the duration combinations worth trying
//! croc cone FILE --phase I [--json]   a phase's contact wrench cone rows and generators
//! croc derive                    rerun the sympy derivation (pinned sympy)
//! croc expand VARIANT            the Rust generated for one curve variant
//! ```
//! Exit codes: 0 feasible (verify: the curve passes), 1 infeasible (verify:
//! a violation), 2 bad input, 3 iteration limit or numerical error, 4
//! internal error.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use croc_cli::{batch, durations, output, plot, report, run, scenario, verify};
use croc_kernel::problem::Status;

#[derive(Parser)]
#[command(
    name = "croc",
    version,
    about = "CROC: is there a dynamically feasible CoM motion between two contact states?"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve a scenario (TOML, or JSON with a .json extension; `-`: standard input).
    Solve {
        /// Scenario file (`-`: standard input, JSON or TOML); the shipped walking step when absent.
        file: Option<PathBuf>,
        /// Print one JSON object instead of the summary.
        #[arg(long)]
        json: bool,
        /// Include the solve time in the JSON (which is otherwise the same,
        /// byte for byte, on every run).
        #[arg(long)]
        timing: bool,
        /// Also draw the answer as an SVG.
        #[arg(long, value_name = "OUT.svg")]
        plot: Option<PathBuf>,
    },
    /// Draw a scenario's answer: the CoM path over each phase's contacts (top and side views), c, dc, ddc against time, a summary.
    Plot {
        /// Scenario file.
        file: PathBuf,
        /// The SVG to write.
        #[arg(short, long, value_name = "OUT.svg")]
        output: PathBuf,
    },
    /// Check a `croc solve --json` result against the scenario's contacts,
    /// kinematics, bounds and boundary conditions, independently of the solver.
    Verify {
        /// Scenario file (`-`: standard input).
        file: PathBuf,
        /// The result, as `croc solve FILE --json` printed it (`-`:
        /// standard input).
        result: PathBuf,
        /// Times checked in each phase.
        #[arg(long, default_value_t = 10_000)]
        samples: usize,
        /// Check the curve alone: its durations need not be one of the
        /// scenario's candidates (`problem.durations`).
        #[arg(long)]
        curve_only: bool,
    },
    /// Solve many scenarios: every .toml/.json in a folder, or the files given.
    Batch {
        /// Folders or files (`-`: one scenario from standard input).
        #[arg(required = true)]
        paths: Vec<PathBuf>,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
        /// With --json: each scenario's whole answer (curves included) as
        /// `result`, as `croc solve --json` prints it.
        #[arg(long, requires = "json")]
        results: bool,
        /// Worker threads (default: one per core).
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
        threads: Option<u32>,
    },
    /// The durations worth trying: every scenario solved on a grid of
    /// phase durations, and a small set of combinations that covers every
    /// scenario one of them makes feasible (greedy set cover).
    Durations {
        /// Folders or files of scenarios, all with the same number of phases.
        #[arg(long, required = true, num_args = 1.., value_name = "DIR|FILES")]
        cover: Vec<PathBuf>,
        /// The durations each phase takes, MIN:MAX:STEP in seconds (the
        /// paper's 0.2 to 2 s by 50 ms).
        #[arg(long, default_value = "0.2:2.0:0.05", value_parser = durations::Grid::parse)]
        grid: durations::Grid,
        /// Most combinations in the cover.
        #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=10_000))]
        most: u32,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
        /// Worker threads (default: one per core).
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
        threads: Option<u32>,
    },
    /// Print a phase's contact wrench cone: rows H w_full <= 0 and generators.
    Cone {
        /// Scenario file.
        file: PathBuf,
        /// Phase index (from 0).
        #[arg(long)]
        phase: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Rerun the sympy derivation and rewrite croc-kernel/curves.json.
    Derive,
    /// Pretty-print the Rust generated for one curve variant: from the
    /// checkout's croc-kernel/curves.json (CROC_ROOT, or the current
    /// directory's), else from the derivation this binary was built with.
    Expand {
        /// Variant name, e.g. c0_dc0_ddc0_ddc1_dc1_c1 (parts in any order).
        variant: String,
    },
}

/// The derivation output the kernel in this binary was generated from, for
/// `croc expand` outside a checkout.
const BUILT_IN_DERIVATION: &str = include_str!("../../croc-kernel/curves.json");

const BAD_INPUT: u8 = 2;
const INTERNAL: u8 = 4;

fn main() -> ExitCode {
    let cli = Cli::parse();
    // The kernel's fixed-capacity workspaces (megabytes for thousands of
    // rows) are built by value before they are boxed: give them room.
    let worker = std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(move || dispatch(cli));
    match worker.map(|w| w.join()) {
        Ok(Ok(code)) => code,
        _ => {
            eprintln!("croc: internal error: the solver thread did not finish");
            ExitCode::from(INTERNAL)
        }
    }
}

fn dispatch(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Solve {
            file,
            json,
            timing,
            plot,
        } => solve(file, json, timing, plot),
        Command::Plot { file, output } => solve(Some(file), false, false, Some(output)),
        Command::Verify {
            file,
            result,
            samples,
            curve_only,
        } => verify_result(file, result, samples, curve_only),
        Command::Batch {
            paths,
            json,
            results,
            threads,
        } => {
            let threads = threads.map_or_else(batch::cores, |n| n as usize);
            batch::run(&paths, json, results, threads)
        }
        Command::Durations {
            cover,
            grid,
            most,
            json,
            threads,
        } => {
            let threads = threads.map_or_else(batch::cores, |n| n as usize);
            durations::run(&cover, &grid, most as usize, json, threads)
        }
        Command::Cone { file, phase, json } => cone(file, phase, json),
        Command::Derive => derive(),
        Command::Expand { variant } => expand(&variant),
    }
}

fn fail(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("croc: {message}");
    ExitCode::from(BAD_INPUT)
}

/// Prints `text` and ends with `code`, quietly on a closed stdout.
fn print(text: &str, code: ExitCode) -> ExitCode {
    output::print(text, code)
}

fn status_code(status: Status) -> ExitCode {
    match status {
        Status::Feasible => ExitCode::SUCCESS,
        Status::Infeasible => ExitCode::from(1),
        Status::IterationLimit | Status::NumericalError | Status::Undecided => ExitCode::from(3),
    }
}

fn solve(file: Option<PathBuf>, json: bool, timing: bool, plot: Option<PathBuf>) -> ExitCode {
    let scenario = match &file {
        Some(path) => scenario::load(path),
        None => scenario::parse(
            scenario::DEFAULT_SCENARIO,
            false,
            scenario::DEFAULT_SCENARIO_FILE,
        ),
    };
    let scenario = match scenario {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let outcome = match run::Runner::default().run(&scenario) {
        Ok(o) => o,
        Err(e) => return fail(e),
    };
    if let Some(out) = &plot {
        if let Err(e) = plot::write_svg(&scenario, &outcome, out) {
            return fail(format!("{}: {e}", out.display()));
        }
    }
    let code = status_code(outcome.solution.status);
    let mut text = String::new();
    if json {
        let mut v = report::json(&scenario, &outcome);
        if timing {
            v["time_us"] = serde_json::json!(outcome.elapsed.as_secs_f64() * 1e6);
        }
        text = format!("{v}\n");
    } else {
        if file.is_none() {
            text += "scenario    the shipped flat-ground walking step (croc-cli/scenarios/walking_step.toml)\n";
        }
        text += &report::summary(&scenario, &outcome);
        if let Some(out) = &plot {
            text += &format!("plot        {}\n", out.display());
        }
    }
    print(&text, code)
}

fn verify_result(file: PathBuf, result: PathBuf, samples: usize, curve_only: bool) -> ExitCode {
    if file.as_os_str() == "-" && result.as_os_str() == "-" {
        return fail("the scenario and the result cannot both be `-` (one standard input)");
    }
    let scenario = match scenario::load(&file) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let answer = match verify::read_result(&result) {
        Ok(a) => a,
        Err(e) => return fail(e),
    };
    match verify::verify_answer(&scenario, &answer, samples, curve_only) {
        Ok((text, passes)) => print(&text, ExitCode::from(if passes { 0 } else { 1 })),
        Err(e) => fail(e),
    }
}

fn cone(file: PathBuf, phase: usize, json: bool) -> ExitCode {
    let scenario = match scenario::load(&file) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let Some(spec) = scenario.phases.get(phase) else {
        return fail(format!(
            "--phase: {phase} is out of range ({} phases)",
            scenario.phases.len()
        ));
    };
    let cones = match run::Runner::default().cones(&scenario) {
        Ok(c) => c,
        Err(e) => return fail(e),
    };
    let Some((rows, rhs)) = &cones[phase] else {
        let text = if json {
            format!("{}\n", serde_json::json!({ "flight": true }))
        } else {
            format!("phase {phase}: flight (no contact: the contact wrench is zero)\n")
        };
        return print(&text, ExitCode::SUCCESS);
    };
    let generators: Vec<[f64; 6]> = match &spec.support {
        scenario::SupportSpec::Contacts(contacts) => run::generators(contacts).unwrap_or_default(),
        scenario::SupportSpec::Rows { .. } | scenario::SupportSpec::Flight => Vec::new(),
    };
    let text = if json {
        format!(
            "{}\n",
            serde_json::json!({ "H": rows, "h": rhs, "generators": generators })
        )
    } else {
        let mut t = format!(
            "phase {phase}: {} rows H w_full <= h{}, {} generators\n",
            rows.len(),
            if rows.is_empty() {
                " (every wrench allowed)"
            } else {
                ""
            },
            generators.len()
        );
        let cells = |v: &[f64; 6]| {
            let c: Vec<String> = v.iter().map(|v| format!("{v:>9.5}")).collect();
            c.join(" ")
        };
        for (row, b) in rows.iter().zip(rhs) {
            t += &format!("  [{}] <= {b}\n", cells(row));
        }
        if !generators.is_empty() {
            t += "generators (the unit edges u of each point p's friction pyramid, as [u; p x u]):\n";
            for g in &generators {
                t += &format!("  [{}]\n", cells(g));
            }
        }
        t
    };
    print(&text, ExitCode::SUCCESS)
}

fn derive() -> ExitCode {
    let root = croc_codegen::python::workspace_root();
    let variants = croc_codegen::python::derivation_dir().join("variants.toml");
    if !variants.is_file() {
        return fail(format!(
            "croc derive runs in a checkout of croc: no derivation/variants.toml in {} or above \
             (run it inside the checkout, or set CROC_ROOT to it)",
            root.display()
        ));
    }
    let status = croc_codegen::python::derivation_command(&[])
        .and_then(|mut c| c.status().map_err(Into::into));
    match status {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(_) => fail("the derivation failed; croc-kernel/curves.json is unchanged"),
        Err(e) => fail(e),
    }
}

fn expand(name: &str) -> ExitCode {
    let known = || {
        croc_kernel::VariantId::ALL
            .iter()
            .map(|v| v.name())
            .collect::<Vec<_>>()
            .join(", ")
    };
    // The parts may come in any order, as in the kernel's lookup.
    let Some(id) = croc_kernel::VariantId::from_name(name) else {
        return fail(format!("unknown variant `{name}` (known: {})", known()));
    };
    // A checkout's derivation output (fresh after `croc derive`, before a
    // rebuild), else the one built in: outside a checkout there is no
    // path to get wrong.
    let path = croc_codegen::python::curves_path();
    let (text, source) = match std::fs::read_to_string(&path) {
        Ok(t) => (std::borrow::Cow::Owned(t), path.display().to_string()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => (
            std::borrow::Cow::Borrowed(BUILT_IN_DERIVATION),
            "the derivation built into croc".to_string(),
        ),
        Err(e) => return fail(format!("{}: {e}", path.display())),
    };
    let derivation = match croc_codegen::load(&text) {
        Ok(d) => d,
        Err(e) => return fail(e),
    };
    match croc_codegen::emit::expand_variant(&derivation, id.name()) {
        Ok(text) => print(&text, ExitCode::SUCCESS),
        Err(e) => fail(format!("{source}: {e}")),
    }
}
