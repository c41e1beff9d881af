//! The durations worth trying (`croc durations --cover`): every scenario
//! solved on a grid of phase durations, then a small set of duration
//! combinations that covers every scenario some combination makes
//! feasible, by greedy set cover (the paper's section IV.B: 46,656
//! combinations sampled, five kept that covered every success).
//!
//! The greedy cover takes, each round, the combination feasible for the
//! most scenarios not covered yet (the lowest index on a tie), then drops
//! any pick the others cover without: a cover within `ln n` of the
//! smallest (set cover is NP-hard; the greedy bound is the classic one),
//! and in practice a few combinations.

use std::borrow::Borrow;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use croc_kernel::problem::Status;

use crate::batch::on_workers;
use crate::scenario::{Scenario, ScenarioError};

/// The cover of tests/results/DURATIONS.md (defined beside the schema
/// that names it, `durations = "steps"`).
pub use crate::scenario::STEP_DURATIONS;

/// Most combinations a grid may have (each scenario is solved once for
/// each).
pub const MAX_COMBINATIONS: usize = 1 << 24;

/// Durations from `min` to `max` (both included) by `step`, seconds: the
/// values each phase takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Shortest duration.
    pub min: f64,
    /// Longest duration.
    pub max: f64,
    /// Step between two durations.
    pub step: f64,
}

impl Grid {
    /// The paper's: 0.2 to 2 s by 50 ms (37 values a phase, both ends
    /// included; the paper's count, 46,656 = 36^3, leaves one end out).
    pub const PAPER: Grid = Grid {
        min: 0.2,
        max: 2.0,
        step: 0.05,
    };

    /// A grid, checked: `0 < min <= max`, `step > 0`, all finite.
    pub fn new(min: f64, max: f64, step: f64) -> Result<Grid, String> {
        if !(min.is_finite() && max.is_finite() && step.is_finite()) {
            return Err(format!(
                "the grid's numbers must be finite, not {min}:{max}:{step}"
            ));
        }
        if min <= 0.0 {
            return Err(format!("the shortest duration must be > 0 s, not {min}"));
        }
        if max < min {
            return Err(format!(
                "the longest duration ({max} s) is below the shortest ({min} s)"
            ));
        }
        if step <= 0.0 {
            return Err(format!("the step must be > 0 s, not {step}"));
        }
        let grid = Grid { min, max, step };
        if (max - min) / step >= MAX_COMBINATIONS as f64 {
            return Err(format!(
                "{min}:{max}:{step} has more than {MAX_COMBINATIONS} values"
            ));
        }
        Ok(grid)
    }

    /// `MIN:MAX:STEP`, in seconds (`0.2:2.0:0.05`).
    pub fn parse(text: &str) -> Result<Grid, String> {
        let parts: Vec<&str> = text.split(':').collect();
        let [min, max, step] = parts.as_slice() else {
            return Err(format!(
                "a grid is MIN:MAX:STEP in seconds (0.2:2.0:0.05), not {text:?}"
            ));
        };
        let number = |what: &str, s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| format!("the grid's {what} is not a number: {s:?}"))
        };
        Grid::new(
            number("MIN", min)?,
            number("MAX", max)?,
            number("STEP", step)?,
        )
    }

    /// The values, shortest first, each rounded to the nanosecond (so that
    /// `0.2 + 3 * 0.05` prints as `0.35`); `max` is included when the steps
    /// reach it to within a millionth of a step.
    pub fn values(&self) -> Vec<f64> {
        let steps = ((self.max - self.min) / self.step + 1e-6).floor() as usize;
        (0..=steps)
            .map(|k| ((self.min + k as f64 * self.step) * 1e9).round() / 1e9)
            .collect()
    }
}

/// Combination `index` of `values` over `out.len()` phases, the last
/// phase's duration changing fastest (the order of nested loops).
pub fn combination(values: &[f64], mut index: usize, out: &mut [f64]) {
    let n = values.len().max(1);
    for slot in out.iter_mut().rev() {
        *slot = values.get(index % n).copied().unwrap_or(0.0);
        index /= n;
    }
}

/// How many combinations `phases` phases of `values` make, if at most
/// [`MAX_COMBINATIONS`].
pub fn combinations(values: usize, phases: usize) -> Option<usize> {
    let mut total = 1usize;
    for _ in 0..phases {
        total = total.checked_mul(values)?;
    }
    (total <= MAX_COMBINATIONS).then_some(total)
}

/// [`combinations`], or the error naming `field` when there are too many.
fn counted(values: usize, phases: usize, field: &str) -> Result<usize, ScenarioError> {
    combinations(values, phases).ok_or_else(|| {
        ScenarioError::new(
            field,
            format!(
                "{values} values a phase over {phases} phases is more than {MAX_COMBINATIONS} combinations: use a coarser grid"
            ),
        )
    })
}

/// The index of the combination `durations` (values of `values`, one per
/// phase), the inverse of [`combination`]; `None` for a duration off the grid.
pub fn index_of(values: &[f64], durations: &[f64]) -> Option<usize> {
    durations.iter().try_fold(0usize, |index, d| {
        let k = values.iter().position(|v| v == d)?;
        Some(index * values.len() + k)
    })
}

/// The verdicts of one scenario over the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdicts {
    /// Bit `k`: combination `k` is feasible.
    feasible: Vec<u64>,
    /// Combinations feasible.
    pub feasible_count: usize,
    /// Combinations proved infeasible.
    pub infeasible_count: usize,
    /// Combinations the solver left undecided (iteration limit, numerical
    /// error, undecided): counted as not feasible.
    pub other_count: usize,
    /// Combinations of more rows than the workspace holds (a time step
    /// over a long duration): not solved, counted as not feasible.
    pub over_capacity: usize,
}

impl Verdicts {
    /// Whether combination `k` is feasible.
    pub fn is_feasible(&self, k: usize) -> bool {
        self.feasible
            .get(k / 64)
            .is_some_and(|w| w >> (k % 64) & 1 == 1)
    }

    /// The feasible combinations, in order.
    pub fn feasible(&self) -> impl Iterator<Item = usize> + '_ {
        self.feasible.iter().enumerate().flat_map(|(w, &word)| {
            let mut bits = word;
            std::iter::from_fn(move || {
                (bits != 0).then(|| {
                    let b = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    64 * w + b
                })
            })
        })
    }
}

/// Solves `s` for every combination of `values` over its phases.
pub fn verdicts(
    runner: &mut crate::run::Runner,
    s: &Scenario,
    values: &[f64],
) -> Result<Verdicts, ScenarioError> {
    let phases = s.phases.len();
    let count = counted(values.len(), phases, "phase")?;
    let mut v = Verdicts {
        feasible: vec![0; count.div_ceil(64)],
        feasible_count: 0,
        infeasible_count: 0,
        other_count: 0,
        over_capacity: 0,
    };
    runner.statuses(
        s,
        count,
        &|k, out| combination(values, k, out),
        &mut |k, status| match status {
            Some(Status::Feasible) => {
                if let Some(word) = v.feasible.get_mut(k / 64) {
                    *word |= 1 << (k % 64);
                }
                v.feasible_count += 1;
            }
            Some(Status::Infeasible) => v.infeasible_count += 1,
            Some(_) => v.other_count += 1,
            None => v.over_capacity += 1,
        },
    )?;
    Ok(v)
}

/// One combination of a cover.
#[derive(Debug, Clone, PartialEq)]
pub struct Pick {
    /// Its index in the grid's combinations.
    pub index: usize,
    /// Its durations, one per phase.
    pub durations: Vec<f64>,
    /// Scenarios it covers that the picks before it do not.
    pub newly: usize,
    /// Scenarios the picks up to it cover.
    pub covered: usize,
}

/// A greedy cover of the feasible scenarios.
#[derive(Debug, Clone, PartialEq)]
pub struct Cover {
    /// The picks, in the order they were taken (each covers the most of
    /// what the ones before leave).
    pub picks: Vec<Pick>,
    /// Scenarios feasible for some combination of the grid.
    pub coverable: usize,
}

/// The greedy cover of `cases`'s feasible combinations (of `values` over
/// `phases`), at most `most` picks.
pub fn greedy_cover(cases: &[Verdicts], values: &[f64], phases: usize, most: usize) -> Cover {
    let count = combinations(values.len(), phases).unwrap_or(0);
    let coverable: Vec<usize> = cases
        .iter()
        .enumerate()
        .filter(|(_, c)| c.feasible_count > 0)
        .map(|(i, _)| i)
        .collect();
    let mut uncovered: Vec<usize> = coverable.clone();
    let mut chosen: Vec<usize> = Vec::new();
    let mut tally = vec![0u32; count];
    while !uncovered.is_empty() && chosen.len() < most {
        tally.iter_mut().for_each(|t| *t = 0);
        for &i in &uncovered {
            if let Some(c) = cases.get(i) {
                for k in c.feasible() {
                    if let Some(t) = tally.get_mut(k) {
                        *t += 1;
                    }
                }
            }
        }
        // The first of the largest: a tie goes to the lowest index.
        let Some((best, _)) = tally
            .iter()
            .enumerate()
            .rev()
            .max_by_key(|(_, &t)| t)
            .filter(|(_, &t)| t > 0)
        else {
            break;
        };
        chosen.push(best);
        uncovered.retain(|&i| !cases.get(i).is_some_and(|c| c.is_feasible(best)));
    }
    // A pick the later ones made redundant goes (the last first).
    let covers = |picks: &[usize], i: usize| {
        picks
            .iter()
            .any(|&k| cases.get(i).is_some_and(|c| c.is_feasible(k)))
    };
    let mut j = chosen.len();
    while j > 0 {
        j -= 1;
        let without: Vec<usize> = chosen
            .iter()
            .enumerate()
            .filter(|&(m, _)| m != j)
            .map(|(_, &k)| k)
            .collect();
        let lost = coverable
            .iter()
            .any(|&i| covers(&chosen, i) && !covers(&without, i));
        if !lost {
            chosen = without;
        }
    }
    let mut picks = Vec::new();
    let mut covered = 0;
    for (m, &k) in chosen.iter().enumerate() {
        let before = chosen.get(..m).unwrap_or(&[]);
        let newly = coverable
            .iter()
            .filter(|&&i| cases.get(i).is_some_and(|c| c.is_feasible(k)) && !covers(before, i))
            .count();
        covered += newly;
        let mut durations = vec![0.0; phases];
        combination(values, k, &mut durations);
        picks.push(Pick {
            index: k,
            durations,
            newly,
            covered,
        });
    }
    Cover {
        picks,
        coverable: coverable.len(),
    }
}

/// The grid's verdicts for every scenario and their cover.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The values each phase takes.
    pub values: Vec<f64>,
    /// Phases of every scenario.
    pub phases: usize,
    /// Each scenario's name and verdicts, in the order given.
    pub cases: Vec<(String, Verdicts)>,
    /// The greedy cover.
    pub cover: Cover,
}

impl Report {
    /// Combinations solved for each scenario.
    pub fn combinations(&self) -> usize {
        combinations(self.values.len(), self.phases).unwrap_or(0)
    }

    /// Solves run over every scenario (the combinations over capacity
    /// not run).
    pub fn solves(&self) -> usize {
        self.cases
            .iter()
            .map(|(_, v)| v.feasible_count + v.infeasible_count + v.other_count)
            .sum()
    }

    /// Solves the solver left undecided.
    pub fn undecided(&self) -> usize {
        self.cases.iter().map(|(_, v)| v.other_count).sum()
    }

    /// Combinations not solved for being over the row capacity.
    pub fn over_capacity(&self) -> usize {
        self.cases.iter().map(|(_, v)| v.over_capacity).sum()
    }

    /// The indices of the scenarios no combination makes feasible.
    pub fn feasible_for_none(&self) -> impl Iterator<Item = usize> + '_ {
        self.cases
            .iter()
            .enumerate()
            .filter(|(_, (_, v))| v.feasible_count == 0)
            .map(|(i, _)| i)
    }
}

/// Solves every scenario (`(name, scenario)`) on the grid, on `threads`
/// workers, and covers them, at most `most` picks. Every scenario must
/// have the same number of phases. `done(n)` is called as the `n`th
/// scenario is finished; when it returns false, the scenarios not started
/// yet are skipped and the cover fails (`stopped`).
pub fn cover<S: Borrow<Scenario> + Sync>(
    scenarios: &[(String, S)],
    grid: &Grid,
    threads: usize,
    most: usize,
    done: &(dyn Fn(usize) -> bool + Sync),
) -> Result<Report, ScenarioError> {
    let Some((first_name, first)) = scenarios.first() else {
        return Err(ScenarioError::new("scenarios", "none given"));
    };
    let phases = first.borrow().phases.len();
    if let Some((name, s)) = scenarios
        .iter()
        .find(|(_, s)| s.borrow().phases.len() != phases)
    {
        return Err(ScenarioError::new(
            name.clone(),
            format!(
                "has {} phases where {first_name} has {phases}: a cover is over scenarios of one phase count",
                s.borrow().phases.len()
            ),
        ));
    }
    let values = grid.values();
    counted(values.len(), phases, "grid")?;
    let finished = AtomicUsize::new(0);
    let stopped = AtomicBool::new(false);
    let answers = on_workers(scenarios, threads, |runner, (name, s)| {
        if stopped.load(Ordering::Relaxed) {
            return Err(ScenarioError::new(name.clone(), "stopped"));
        }
        let answer = verdicts(runner, s.borrow(), &values)
            .map_err(|e| ScenarioError::new(format!("{name}: {}", e.field), e.message));
        if !done(finished.fetch_add(1, Ordering::Relaxed) + 1) {
            stopped.store(true, Ordering::Relaxed);
        }
        answer
    });
    if stopped.load(Ordering::Relaxed) {
        return Err(ScenarioError::new("scenarios", "stopped"));
    }
    let mut cases = Vec::with_capacity(scenarios.len());
    for ((name, _), answer) in scenarios.iter().zip(answers) {
        let verdicts = answer.unwrap_or_else(|| {
            Err(ScenarioError::new(
                name.clone(),
                "internal error: its worker did not finish",
            ))
        })?;
        cases.push((name.clone(), verdicts));
    }
    let all: Vec<Verdicts> = cases.iter().map(|(_, v)| v.clone()).collect();
    let cover = greedy_cover(&all, &values, phases, most);
    Ok(Report {
        values,
        phases,
        cases,
        cover,
    })
}

/// `croc durations --cover`: reads the scenarios, covers them on `grid`,
/// prints the cover (a table, or JSON); exit 0, or 2 on bad input.
#[cfg(feature = "command")]
pub fn run(
    paths: &[std::path::PathBuf],
    grid: &Grid,
    most: usize,
    json: bool,
    threads: usize,
) -> std::process::ExitCode {
    use std::io::IsTerminal;
    use std::process::ExitCode;

    let fail = |e: &dyn std::fmt::Display| {
        eprintln!("croc: {e}");
        ExitCode::from(2)
    };
    let files = match crate::batch::scenario_files(paths) {
        Ok(f) => f,
        Err(e) => return fail(&e),
    };
    let mut scenarios = Vec::with_capacity(files.len());
    for file in &files {
        match crate::scenario::load(file) {
            Ok(s) => scenarios.push((file.display().to_string(), s)),
            Err(e) => return fail(&e),
        }
    }
    let phases = scenarios.first().map_or(0, |(_, s)| s.phases.len());
    let values = grid.values().len();
    let per_scenario = combinations(values, phases).unwrap_or(0);
    // The bar counts solves: a scenario is one grid's worth of them.
    let bar = if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new((scenarios.len() * per_scenario) as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:40} {human_pos}/{human_len} solves, {per_sec}, {eta} left",
    ) {
        bar.set_style(style);
    }
    let report = cover(&scenarios, grid, threads, most, &|_| {
        bar.inc(per_scenario as u64);
        true
    });
    bar.finish_and_clear();
    let report = match report {
        Ok(r) => r,
        Err(e) => return fail(&e),
    };
    let text = if json {
        format!("{}\n", report_json(grid, &report))
    } else {
        report_table(grid, &report)
    };
    crate::output::print(&text, ExitCode::SUCCESS)
}

/// The report as JSON: the grid, each scenario's counts, the cover, the
/// scenarios no combination makes feasible.
pub fn report_json(grid: &Grid, r: &Report) -> serde_json::Value {
    use serde_json::json;
    let cases: Vec<_> = r
        .cases
        .iter()
        .map(|(name, v)| {
            json!({
                "file": name,
                "feasible": v.feasible_count,
                "infeasible": v.infeasible_count,
                "other": v.other_count,
                "over_capacity": v.over_capacity,
            })
        })
        .collect();
    let picks: Vec<_> = r
        .cover
        .picks
        .iter()
        .map(|p| json!({ "durations": p.durations, "newly": p.newly, "covered": p.covered }))
        .collect();
    let never: Vec<&str> = r
        .feasible_for_none()
        .filter_map(|i| r.cases.get(i).map(|(n, _)| n.as_str()))
        .collect();
    json!({
        "grid": { "min": grid.min, "max": grid.max, "step": grid.step, "values": r.values.len() },
        "phases": r.phases,
        "combinations": r.combinations(),
        "scenarios": cases,
        "coverable": r.cover.coverable,
        "cover": picks,
        "durations": r.cover.picks.iter().map(|p| &p.durations).collect::<Vec<_>>(),
        "feasible_for_none": never,
    })
}

/// The report as the command's table, ending with the cover as a
/// scenario's `durations` line.
pub fn report_table(grid: &Grid, r: &Report) -> String {
    let combos = r.combinations();
    let mut t = format!(
        "grid        {} to {} s by {} s: {} durations a phase, {} phases, {combos} combinations\n",
        grid.min,
        grid.max,
        grid.step,
        r.values.len(),
        r.phases
    );
    let (solved, undecided, over) = (r.solves(), r.undecided(), r.over_capacity());
    t += &format!(
        "scenarios   {}: {} feasible for some combination, {} for none\n",
        r.cases.len(),
        r.cover.coverable,
        r.cases.len() - r.cover.coverable
    );
    t += &format!("solves      {solved} ({undecided} undecided, counted as not feasible; {over} combinations over the row capacity, not solved)\n\n");
    t += &format!(
        "{:>3}  {:<28}  {:>7}  {:>14}\n",
        "k", "durations (s)", "newly", "covered"
    );
    let share = |n: usize| {
        if r.cover.coverable == 0 {
            0.0
        } else {
            100.0 * n as f64 / r.cover.coverable as f64
        }
    };
    for (k, p) in r.cover.picks.iter().enumerate() {
        t += &format!(
            "{:>3}  {:<28}  {:>7}  {:>6} {:>6.1}%\n",
            k + 1,
            format!("{:?}", p.durations),
            p.newly,
            p.covered,
            share(p.covered)
        );
    }
    let left = r.cover.coverable - r.cover.picks.last().map_or(0, |p| p.covered);
    if left > 0 {
        t += &format!("({left} coverable scenarios left: raise --most)\n");
    }
    let list: Vec<String> = r
        .cover
        .picks
        .iter()
        .map(|p| format!("{:?}", p.durations))
        .collect();
    t += &format!("\ndurations = [{}]\n", list.join(", "));
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn verdicts_of(count: usize, feasible: &[usize]) -> Verdicts {
        let mut v = Verdicts {
            feasible: vec![0; count.div_ceil(64)],
            feasible_count: feasible.len(),
            infeasible_count: count - feasible.len(),
            other_count: 0,
            over_capacity: 0,
        };
        for &k in feasible {
            v.feasible[k / 64] |= 1 << (k % 64);
        }
        v
    }

    /// The list is the one tests/results/DURATIONS.md measured.
    #[test]
    fn step_durations_are_the_measured_cover() {
        let results = include_str!("../../tests/results/DURATIONS.md");
        let line = results
            .lines()
            .find(|l| l.starts_with("durations = [["))
            .unwrap_or_default();
        let ours: Vec<String> = STEP_DURATIONS.iter().map(|d| format!("{d:?}")).collect();
        assert_eq!(line, format!("durations = [{}]", ours.join(", ")));
    }

    #[test]
    fn the_paper_grid_has_37_values_from_0_2_to_2() {
        let v = Grid::PAPER.values();
        assert_eq!(v.len(), 37);
        assert_eq!((v[0], v[3], v[36]), (0.2, 0.35, 2.0));
        assert_eq!(combinations(v.len(), 3), Some(50_653));
    }

    #[test]
    fn a_bad_grid_is_refused_by_name() {
        assert!(Grid::parse("0.2:2.0").unwrap_err().contains("MIN:MAX:STEP"));
        assert!(Grid::parse("0:2:0.1").unwrap_err().contains("> 0"));
        assert!(Grid::parse("1:0.5:0.1").unwrap_err().contains("below"));
        assert!(Grid::parse("0.2:2:x").unwrap_err().contains("STEP"));
        assert!(Grid::parse("0.2:2:0").unwrap_err().contains("step"));
        assert!(Grid::parse("0.2:1e9:1e-9")
            .unwrap_err()
            .contains("more than"));
    }

    #[test]
    fn index_of_inverts_combination() {
        let values = [0.2, 0.4, 0.6, 0.8];
        let mut out = [0.0; 3];
        for k in 0..64 {
            combination(&values, k, &mut out);
            assert_eq!(index_of(&values, &out), Some(k));
        }
        assert_eq!(index_of(&values, &[0.2, 0.5, 0.2]), None);
    }

    #[test]
    fn combinations_count_like_nested_loops() {
        let values = [0.1, 0.2, 0.3];
        let mut out = [0.0; 2];
        combination(&values, 0, &mut out);
        assert_eq!(out, [0.1, 0.1]);
        combination(&values, 1, &mut out);
        assert_eq!(out, [0.1, 0.2]);
        combination(&values, 5, &mut out);
        assert_eq!(out, [0.2, 0.3]);
        combination(&values, 8, &mut out);
        assert_eq!(out, [0.3, 0.3]);
    }

    #[test]
    fn the_cover_takes_the_largest_first_and_drops_what_it_made_redundant() {
        // Six combinations, six scenarios (the last feasible for none).
        // 0 and 4 tie at three: the lower index goes first, then 4 covers
        // the two left.
        let cases = [
            verdicts_of(6, &[0, 1]),
            verdicts_of(6, &[0, 2]),
            verdicts_of(6, &[0, 4]),
            verdicts_of(6, &[4]),
            verdicts_of(6, &[3, 4]),
            verdicts_of(6, &[]),
        ];
        let cover = greedy_cover(&cases, &[0.5, 1.0, 1.5, 2.0, 2.5, 3.0], 1, 10);
        assert_eq!(cover.coverable, 5);
        let taken: Vec<(usize, usize, usize)> = cover
            .picks
            .iter()
            .map(|p| (p.index, p.newly, p.covered))
            .collect();
        assert_eq!(taken, [(0, 3, 3), (4, 2, 5)]);
        assert_eq!(cover.picks[1].durations, [2.5]);
    }

    #[test]
    fn a_pick_the_later_ones_cover_is_dropped() {
        // Greedy: 0 covers {0, 1, 2}; then 1 covers {3} and 2 covers {4}:
        // but 1 and 2 also cover 0-2 between them, so 0 goes.
        let cases = [
            verdicts_of(3, &[0, 1]),
            verdicts_of(3, &[0, 1]),
            verdicts_of(3, &[0, 2]),
            verdicts_of(3, &[1]),
            verdicts_of(3, &[2]),
        ];
        let cover = greedy_cover(&cases, &[1.0, 2.0, 3.0], 1, 10);
        let taken: Vec<usize> = cover.picks.iter().map(|p| p.index).collect();
        assert_eq!(taken, [1, 2]);
        assert_eq!(cover.picks.last().map(|p| p.covered), Some(5));
    }

    #[test]
    fn at_most_the_picks_asked_for() {
        let cases = [
            verdicts_of(3, &[0]),
            verdicts_of(3, &[1]),
            verdicts_of(3, &[2]),
        ];
        let cover = greedy_cover(&cases, &[1.0, 2.0, 3.0], 1, 2);
        assert_eq!(cover.picks.len(), 2);
        assert_eq!(cover.picks[1].covered, 2);
    }
}
