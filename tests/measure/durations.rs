//! The durations worth trying (`tests/results/DURATIONS.md`): random
//! walking steps and platform steps of three phases (both feet, one foot
//! while the other swings, both feet again), each solved on the paper's
//! grid of 0.2 to 2 s by 50 ms a phase (50,653 combinations), and the
//! greedy cover of every step some combination makes feasible
//! (`croc_cli::durations`, the code behind `croc durations --cover`).
//!
//! ```text
//! cargo run --release -p croc-tests --bin measure -- durations [CASES]          # rewrites DURATIONS.md
//! cargo run --release -p croc-tests --bin measure -- durations-cases DIR [CASES]  # the steps as scenario files
//! ```
//!
//! The steps are of the reference's test robot (50 kg, feet 0.2172 x
//! 0.138 m): feet 0.16-0.24 m apart with a yaw of up to 0.2 rad each, a
//! step of 0.05-0.4 m forward (and up to 0.05 m sideways); half of them
//! onto a platform 0.05-0.25 m high, a third of those tilted up to 20
//! degrees. The CoM starts above the first support and ends above the
//! last, 0.75-0.85 m over the ground it stands on, at a speed of up to
//! 0.3 m/s forward, from a rest acceleration; the curve is the walking
//! step's (position, velocity and acceleration fixed at both ends),
//! continuous formulation, friction 0.5-1.0.

use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

use croc_cli::durations::{self, Grid, Report};
use croc_tests::rng;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

/// The seed of DURATIONS.md.
const SEED: u64 = 0xd0_2a71;
/// Its steps.
pub const CASES: usize = 600;

/// A foot as the schema writes it: centre, yaw about its normal (a
/// rotation matrix whose z column is the normal), friction.
fn foot(center: [f64; 3], yaw: f64, tilt: f64, mu: f64) -> Value {
    // Tilted about the world y axis by `tilt` (the surface rising along x
    // leans its normal back), then yawed about that normal.
    let (sy, cy) = yaw.sin_cos();
    let (st, ct) = tilt.sin_cos();
    // R = R_y(-tilt) * R_z(yaw): columns are the length, width, normal axes.
    let rz = [[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]];
    let ry = [[ct, 0.0, -st], [0.0, 1.0, 0.0], [st, 0.0, ct]];
    let mut r = [[0.0; 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| ry[i][k] * rz[k][j]).sum();
        }
    }
    json!({
        "rectangle": { "center": center, "rotation": r, "length": 0.2172, "width": 0.138 },
        "mu": mu,
    })
}

/// One random step as a scenario (`platform`: the swing foot lands on a
/// platform).
pub fn random_step(rng: &mut ChaCha8Rng, platform: bool) -> Value {
    let mu = rng.gen_range(0.5..1.0);
    let half = rng.gen_range(0.08..0.12);
    let left_swings = rng.gen_bool(0.5);
    let (stance_y, swing_y) = if left_swings {
        (-half, half)
    } else {
        (half, -half)
    };
    let stance_x = rng.gen_range(-0.05..0.05);
    let stance_yaw = rng.gen_range(-0.2..0.2);
    let swing_from = [rng.gen_range(-0.05..0.05), swing_y, 0.0];
    let swing_yaw = rng.gen_range(-0.2..0.2);
    let (height, tilt) = if platform {
        let tilt = if rng.gen_bool(1.0 / 3.0) {
            rng.gen_range(-20f64..20.0).to_radians()
        } else {
            0.0
        };
        (rng.gen_range(0.05..0.25), tilt)
    } else {
        (0.0, 0.0)
    };
    let landed = [
        swing_from[0] + rng.gen_range(0.05..0.4),
        swing_y + rng.gen_range(-0.05..0.05),
        height,
    ];
    let landed_yaw = rng.gen_range(-0.2..0.2);
    let stance = [stance_x, stance_y, 0.0];
    let stance_foot = foot(stance, stance_yaw, 0.0, mu);
    let first = [stance_foot.clone(), foot(swing_from, swing_yaw, 0.0, mu)];
    let single = [stance_foot.clone()];
    let last = [stance_foot, foot(landed, landed_yaw, tilt, mu)];
    let above = |a: [f64; 3], b: [f64; 3], rng: &mut ChaCha8Rng| {
        let ground = a[2].max(b[2]);
        [
            0.5 * (a[0] + b[0]) + rng.gen_range(-0.03..0.03),
            0.5 * (a[1] + b[1]) + rng.gen_range(-0.03..0.03),
            ground + rng.gen_range(0.75..0.85),
        ]
    };
    let start = above(stance, swing_from, rng);
    let goal = above(stance, landed, rng);
    let speed = |rng: &mut ChaCha8Rng| [rng.gen_range(0.0..0.3), rng.gen_range(-0.1..0.1), 0.0];
    let start_dc = speed(rng);
    let goal_dc = speed(rng);
    // The CoM 0.6-0.95 m above the highest contact of each phase.
    let kinematics = |top: f64| json!({ "A": [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]], "b": [top + 0.95, -(top + 0.6)] });
    json!({
        "schema": 1,
        "robot": { "mass": 50.0, "gravity": [0.0, 0.0, -9.81] },
        "problem": {
            "kind": "transition",
            "constraints": ["init_pos", "init_vel", "init_acc", "end_pos", "end_vel", "end_acc"],
            "formulation": "continuous",
            "cost": "acceleration",
            "durations": [[0.6, 0.6, 0.6]],
        },
        "init": { "c": start, "dc": start_dc },
        "goal": { "c": goal, "dc": goal_dc },
        "phase": [
            { "contacts": first, "kinematics": kinematics(0.0) },
            { "contacts": single, "kinematics": kinematics(0.0) },
            { "contacts": last, "kinematics": kinematics(height) },
        ],
    })
}

/// The steps: walking steps first, then platform steps, each read by the
/// command's parser (named `walking_NNN` / `platform_NNN`).
fn steps(cases: usize) -> Vec<(String, Value)> {
    let mut rng = rng(SEED);
    (0..cases)
        .map(|i| {
            let platform = i >= cases / 2;
            let name = if platform {
                format!("platform_{:03}", i - cases / 2)
            } else {
                format!("walking_{i:03}")
            };
            (name, random_step(&mut rng, platform))
        })
        .collect()
}

/// Writes the steps as `DIR/NAME.json`, for `croc durations --cover DIR`.
pub fn write_cases(dir: &Path, cases: usize) {
    std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for (name, value) in steps(cases) {
        let path = dir.join(format!("{name}.json"));
        std::fs::write(&path, format!("{value:#}\n"))
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    eprintln!("{cases} steps written to {}", dir.display());
}

/// Covers the steps on the paper's grid and rewrites DURATIONS.md.
pub fn run(cases: usize) {
    let started = Instant::now();
    let scenarios: Vec<_> = steps(cases)
        .into_iter()
        .map(|(name, value)| {
            let s = croc_cli::scenario::from_value(&value, &name)
                .unwrap_or_else(|e| panic!("{name}: the step is refused: {e}"));
            (name, s)
        })
        .collect();
    let grid = Grid::PAPER;
    let threads = croc_cli::batch::cores();
    let report = durations::cover(&scenarios, &grid, threads, 20, &|done| {
        if done % 50 == 0 {
            eprintln!(
                "{done}/{cases} steps, {:.0} s",
                started.elapsed().as_secs_f64()
            );
        }
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    // Each family alone too: does one family's cover serve the other?
    let family = |prefix: &str| -> Report {
        let cases: Vec<_> = report
            .cases
            .iter()
            .filter(|(n, _)| n.starts_with(prefix))
            .cloned()
            .collect();
        let all: Vec<_> = cases.iter().map(|(_, v)| v.clone()).collect();
        Report {
            cover: durations::greedy_cover(&all, &report.values, 3, 20),
            cases,
            ..report.clone()
        }
    };
    let walking = family("walking");
    let platform = family("platform");
    let text = markdown(
        &grid,
        &report,
        &walking,
        &platform,
        started.elapsed().as_secs_f64(),
    );
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("results/DURATIONS.md");
    std::fs::write(&out, text).unwrap_or_else(|e| panic!("{}: {e}", out.display()));
    println!("{}", durations::report_table(&grid, &report));
    eprintln!("wrote {}", out.display());
}

/// How many of `of`'s steps the combinations `cover` cover, and how many
/// of them some combination covers.
fn covered_by(cover: &[Vec<f64>], of: &Report) -> (usize, usize) {
    let picks: Vec<usize> = cover
        .iter()
        .filter_map(|d| durations::index_of(&of.values, d))
        .collect();
    let covered = of
        .cases
        .iter()
        .filter(|(_, v)| picks.iter().any(|&k| v.is_feasible(k)))
        .count();
    (covered, of.cover.coverable)
}

fn markdown(
    grid: &Grid,
    all: &Report,
    walking: &Report,
    platform: &Report,
    seconds: f64,
) -> String {
    let combos = all.combinations();
    let (solves, undecided) = (all.solves(), all.undecided());
    let feasible_share: Vec<f64> = all
        .cases
        .iter()
        .filter(|(_, v)| v.feasible_count > 0)
        .map(|(_, v)| v.feasible_count as f64 / combos as f64)
        .collect();
    let median = {
        let mut s = feasible_share.clone();
        s.sort_by(f64::total_cmp);
        s.get(s.len() / 2).copied().unwrap_or(0.0)
    };
    let mut t = String::new();
    let _ = writeln!(t, "# The durations worth trying\n");
    let _ = writeln!(
        t,
        "Written by `cargo run --release -p croc-tests --bin measure -- durations` \
         (tests/measure/durations.rs; {seconds:.0} s on this machine's {} cores, shared with other work). \
         The same cover for your own scenarios: `croc durations --cover DIR` \
         (docs/COMMAND.md), or `croc.cover_durations` from Python.\n",
        croc_cli::batch::cores()
    );
    let _ = writeln!(
        t,
        "The paper (section IV.B) sampled each phase's duration from 0.2 to 2 s by \
         50 ms, solved every combination on several thousand transitions, and found \
         five combinations that covered every success. Here: {} random three-phase \
         steps of the reference's test robot ({} walking steps on flat ground, {} onto \
         platforms 0.05-0.25 m high, a third of those tilted up to 20 degrees; \
         tests/measure/durations.rs says how they are drawn), each solved for every \
         combination of {} to {} s by {} s ({} durations a phase, {combos} \
         combinations: {solves} solves, {undecided} left undecided and counted as not \
         feasible), continuous formulation, the walking step's curve (position, \
         velocity and acceleration fixed at both ends).\n",
        all.cases.len(),
        walking.cases.len(),
        platform.cases.len(),
        grid.min,
        grid.max,
        grid.step,
        all.values.len()
    );
    let _ = writeln!(
        t,
        "{} of the {} steps are feasible for some combination ({} walking, {} platform); \
         {} for none on the grid, in this formulation. Of the combinations, a \
         feasible step takes a median {:.1}%.\n",
        all.cover.coverable,
        all.cases.len(),
        walking.cover.coverable,
        platform.cover.coverable,
        all.cases.len() - all.cover.coverable,
        100.0 * median
    );
    let table = |t: &mut String, r: &Report| {
        let _ = writeln!(
            t,
            "| k | durations (s) | newly covered | covered | of the coverable |"
        );
        let _ = writeln!(t, "|---:|---|---:|---:|---:|");
        for (k, p) in r.cover.picks.iter().enumerate() {
            let _ = writeln!(
                t,
                "| {} | {:?} | {} | {} | {:.1}% |",
                k + 1,
                p.durations,
                p.newly,
                p.covered,
                100.0 * p.covered as f64 / r.cover.coverable.max(1) as f64
            );
        }
        let _ = writeln!(t);
    };
    let _ = writeln!(t, "## The cover of every step\n");
    let _ = writeln!(
        t,
        "Greedy set cover (croc_cli::durations: each round the combination feasible for \
         the most steps not yet covered, the lowest on a tie; then any pick the others \
         make redundant dropped). Coverage against the cover's size:\n"
    );
    table(&mut t, all);
    let set: Vec<Vec<f64>> = all
        .cover
        .picks
        .iter()
        .map(|p| p.durations.clone())
        .collect();
    let _ = writeln!(
        t,
        "As a scenario's candidates (`search = \"first\"` tries them in this order, \
         most covering first); `problem.durations = \"steps\"` names this list \
         (`croc_cli::durations::STEP_DURATIONS`, `croc.STEP_DURATIONS`):\n"
    );
    let list: Vec<String> = set.iter().map(|d| format!("{d:?}")).collect();
    let _ = writeln!(t, "```toml\ndurations = [{}]\n```\n", list.join(", "));
    let _ = writeln!(t, "## Each family alone\n");
    for (name, r, other) in [
        ("Walking steps", walking, platform),
        ("Platform steps", platform, walking),
    ] {
        let _ = writeln!(
            t,
            "{name}: {} of {} coverable.\n",
            r.cover.coverable,
            r.cases.len()
        );
        table(&mut t, r);
        let own: Vec<Vec<f64>> = r.cover.picks.iter().map(|p| p.durations.clone()).collect();
        let (c, n) = covered_by(&own, other);
        let _ = writeln!(
            t,
            "This family's cover covers {c} of the other family's {n} coverable steps.\n"
        );
    }
    let _ = writeln!(t, "## Reading it\n");
    let _ = writeln!(
        t,
        "- The greedy cover is within a factor `ln n` of the smallest (set cover is \
         NP-hard); the redundancy pass removes picks the later ones make unneeded.\n\
         - A step no combination covers is infeasible on the whole grid, for this \
         formulation: the continuous one is conservative (CONSERVATIVENESS.md), and \
         adaptive refinement proves some of them feasible.\n\
         - A planner that tries the list in order solves at most its length in QPs per \
         transition, and the first ones cover most steps."
    );
    t
}
