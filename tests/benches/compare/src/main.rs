//! Side-by-side benchmarks: every case runs on this tree's kernel ("new")
//! and on a baseline revision's ("base") in the same process, in
//! alternating rounds, so that the ratio is measured under the same
//! machine load. Clarabel runs on the same rows for the cases that compare
//! with it. `../run.sh` drives it and writes the results file.
//!
//! ```text
//! croc-compare time [FILTER]        median ns per call, both sides, as TSV
//! croc-compare count SIDE CASE N    runs one case N times (for valgrind)
//! croc-compare list                 the case names
//! croc-compare qp                   both sides' QP answers on the QP cases
//! ```

mod suite;

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use suite::{Case, QpRows};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../..")
}

fn scenarios() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("croc-cli/scenarios"))
        .expect("the shipped scenarios")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// Rows for the QP alone: the walking step's, assembled by this tree's
/// kernel, discretized with as many points per phase as brings the count
/// nearest each target; and the two continuous transitions' own rows.
fn qp_rows() -> Vec<QpRows> {
    use croc_cli::run::Runner;
    use croc_kernel::problem::{solve, Formulation, Workspace};
    let mut out = Vec::new();
    let mut ws: Box<Workspace<f64, 8192>> = Box::default();
    let mut assembled = |name: &str, file: &str, k: Option<usize>| {
        let mut s = croc_cli::scenario::load(&root().join("croc-cli/scenarios").join(file))
            .expect("a shipped scenario");
        if let Some(k) = k {
            s.problem.formulation = Formulation::PointsPerPhase(k);
        }
        let durations = Runner::default().run(&s).expect("it solves").durations;
        let cones = Runner::default().cones(&s).expect("its cones");
        let phases = suite::new::phases(&s, &cones);
        let p = suite::new::problem(&s, &phases);
        let _ = solve(&p, &durations, &mut ws);
        QpRows {
            name: name.to_string(),
            rows: ws.rows().collect(),
            rhs: ws.rhs().to_vec(),
            reference: s.problem.start.c,
        }
    };
    for target in [300usize, 1000, 3000] {
        let mut best: Option<QpRows> = None;
        for k in 2..=64 {
            let q = assembled("", "walking_step.toml", Some(k));
            let count = q.rows.len();
            let better = best
                .as_ref()
                .is_none_or(|b| q.rows.len().abs_diff(target) < b.rows.len().abs_diff(target));
            if better {
                best = Some(QpRows {
                    name: format!("{} rows (walking step, {k} points per phase)", q.rows.len()),
                    ..q
                });
            }
            if count > target {
                break;
            }
        }
        out.extend(best);
    }
    for (name, file) in [
        ("walking step rows", "walking_step.toml"),
        ("inclined platform rows", "inclined_platform.toml"),
    ] {
        let q = assembled("", file, None);
        out.push(QpRows {
            name: format!("{name} ({})", q.rows.len()),
            ..q
        });
    }
    out
}

/// Clarabel (interior point, default settings) on the same QP as the
/// "QP alone" cases: the same rows, the same objective.
fn clarabel_cases(qp: &[QpRows], want: &dyn Fn(&str) -> bool) -> Vec<Case> {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT};
    let mut out = Vec::new();
    for q in qp {
        let name = format!("QP alone: {}", q.name);
        if !want(&name) {
            continue;
        }
        let (rows, rhs, reference) = (q.rows.clone(), q.rhs.clone(), q.reference);
        out.push(Case {
            name,
            run: Box::new(move || {
                // The rows are handed over as the caller has them: dense.
                let dense: Vec<Vec<f64>> = rows.iter().map(|r| r.to_vec()).collect();
                let a = CscMatrix::from(&dense);
                let p = CscMatrix::identity(3);
                let linear: Vec<f64> = reference.iter().map(|v| -v).collect();
                let settings = DefaultSettingsBuilder::default()
                    .verbose(false)
                    .build()
                    .expect("valid settings");
                let cones = [NonnegativeConeT(rows.len())];
                let mut solver = DefaultSolver::new(&p, &linear, &a, &rhs, &cones, settings)
                    .expect("a well-formed problem");
                solver.solve();
                black_box(solver.solution.x[0]).to_bits() & 1
            }),
        });
    }
    out
}

/// Nanoseconds per call over `iterations` calls. (Never inlined: valgrind
/// counts instructions inside it only, `--toggle-collect=*batch*`.)
#[inline(never)]
fn batch(run: &mut dyn FnMut() -> u64, iterations: u64) -> f64 {
    let start = Instant::now();
    let mut sink = 0u64;
    for _ in 0..iterations {
        sink = sink.wrapping_add(run());
    }
    black_box(sink);
    start.elapsed().as_nanos() as f64 / iterations as f64
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// `croc batch`'s work (read and solve every scenario) on the shipped
/// scenarios, twenty times over, on one thread and on every core: this
/// tree only (the baseline had no threads).
fn batch_cases(want: &dyn Fn(&str) -> bool) -> Vec<Case> {
    let files: Vec<PathBuf> = (0..20).flat_map(|_| scenarios()).collect();
    let cores = croc_cli::batch::cores();
    let mut threads = vec![1];
    if cores > 1 {
        threads.push(cores);
    }
    let mut out = Vec::new();
    for n in threads {
        let name = format!("batch: {} scenarios, {n} thread(s)", files.len());
        if !want(&name) {
            continue;
        }
        let files = files.clone();
        out.push(Case {
            name,
            run: Box::new(move || {
                let rows = croc_cli::batch::solve_all(&files, n, false, &|_| {});
                rows.iter().filter(|r| r.status.is_ok()).count() as u64
            }),
        });
    }
    out
}

struct Sides {
    new: Vec<Case>,
    base: Vec<Case>,
    clarabel: Vec<Case>,
}

fn build(want: &dyn Fn(&str) -> bool, with_qp: bool) -> Sides {
    let files = scenarios();
    // Assembling the QP's rows takes a while under valgrind: only when asked.
    let qp = if with_qp { qp_rows() } else { Vec::new() };
    Sides {
        new: {
            let mut new = suite::new::cases(&files, &qp, want);
            new.extend(batch_cases(want));
            new
        },
        base: suite::base::cases(&files, &qp, want),
        clarabel: clarabel_cases(&qp, want),
    }
}

/// Median time per call of each side, rounds alternating between them (and
/// the order within a round alternating too), one batch of about 2 ms per
/// side per round.
fn time(filter: &str) {
    let mut sides = build(&|n| n.contains(filter), true);
    println!("case\tbase_ns\tnew_ns\tclarabel_ns");
    const ROUNDS: usize = 15;
    for new in sides.new.iter_mut() {
        let mut base = sides.base.iter_mut().find(|c| c.name == new.name);
        let mut clarabel = sides.clarabel.iter_mut().find(|c| c.name == new.name);
        let mut iterations = 1u64;
        while batch(&mut new.run, iterations) * (iterations as f64) < 2.0e6 && iterations < 1 << 24
        {
            iterations *= 2;
        }
        let (mut tn, mut tb, mut tc) = (Vec::new(), Vec::new(), Vec::new());
        for round in 0..ROUNDS {
            let mut base_round = |tb: &mut Vec<f64>| {
                if let Some(b) = base.as_mut() {
                    tb.push(batch(&mut b.run, iterations));
                }
            };
            if round % 2 == 0 {
                tn.push(batch(&mut new.run, iterations));
                base_round(&mut tb);
            } else {
                base_round(&mut tb);
                tn.push(batch(&mut new.run, iterations));
            }
        }
        if let Some(c) = clarabel.as_mut() {
            let reps = (iterations / 50).max(3);
            for _ in 0..5 {
                tc.push(batch(&mut c.run, reps));
            }
        }
        let show = |v: &mut Vec<f64>| {
            if v.is_empty() {
                "-".to_string()
            } else {
                format!("{:.0}", median(v))
            }
        };
        println!(
            "{}\t{}\t{}\t{}",
            new.name,
            show(&mut tb),
            show(&mut tn),
            show(&mut tc)
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["qp"] => qp_stats(),
        ["list"] => {
            for c in build(&|_| true, true).new {
                println!("{}", c.name);
            }
        }
        ["time"] => time(""),
        ["time", filter] => time(filter),
        ["count", side, case, n] => {
            let mut sides = build(&|name| name == *case, case.starts_with("QP alone"));
            let cases = match *side {
                "new" => &mut sides.new,
                "base" => &mut sides.base,
                _ => &mut sides.clarabel,
            };
            let n: u64 = n.parse().expect("a count");
            if let Some(c) = cases.iter_mut().find(|c| c.name == *case) {
                batch(&mut c.run, n);
            }
        }
        _ => {
            eprintln!("usage: croc-compare time [FILTER] | count new|base CASE N | list | qp");
            std::process::exit(2);
        }
    }
}

/// Both sides' answers and iteration counts on the QP cases; exits 1 when
/// they differ (a faster QP must still give the same answer).
fn qp_stats() {
    for q in qp_rows() {
        let hessian = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let linear = q.reference.map(|v| -v);
        let set = croc_kernel::solver::DenseRows {
            rows: &q.rows,
            rhs: &q.rhs,
        };
        let s = croc_kernel::solver::solve_qp::<f64, 3, 4>(
            &hessian,
            &linear,
            &set,
            &Default::default(),
        );
        let set2 = base_kernel::solver::DenseRows {
            rows: &q.rows,
            rhs: &q.rhs,
        };
        let s2 = base_kernel::solver::solve_qp::<f64, 3, 4>(
            &hessian,
            &linear,
            &set2,
            &Default::default(),
        );
        println!(
            "{}: new {:?} {} {:?} | base {:?} {} {:?}",
            q.name, s.status, s.iterations, s.x, s2.status, s2.iterations, s2.x
        );
        let apart =
            s.x.iter()
                .zip(&s2.x)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        if format!("{:?}", s.status) != format!("{:?}", s2.status) || apart > 1e-9 {
            eprintln!("{}: the two kernels disagree ({apart:e} apart)", q.name);
            std::process::exit(1);
        }
    }
}
