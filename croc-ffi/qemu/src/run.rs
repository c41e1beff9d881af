//! The cases and what is printed of them, the same on the host and on the
//! target: the answers (compared line by line between the two) and, where
//! a [`Meter`] measures, what each call cost (checked against `budgets`).

use core::fmt;

use croc_ffi::CrocProblem;
use croc_kernel::cone::{wrench_cone, ConeWorkspace, HalfSpaces};
use croc_kernel::problem::{
    solve, Cost, Phase, Problem, Settings, Support, WrenchCone, MAX_PHASES,
};
use croc_kernel::variants::C0Dc0Dc1C1;
use croc_kernel::Variant;

use crate::c_abi;
pub use crate::case::{Case, CasePhase, R};

/// Rows of the workspace (the walking step with its kinematics needs 742).
pub const ROWS: usize = 1024;
/// Rays of the cone workspace.
pub const RAYS: usize = 512;
/// Rows of one phase's cone.
pub const CONE_ROWS: usize = 192;

/// The workspace type of every solve here.
pub type Workspace = croc_kernel::problem::Workspace<R, ROWS>;

/// What one measured call cost on the target.
#[derive(Clone, Copy, Debug)]
pub struct Figures {
    /// Instructions retired, to the counter's resolution.
    pub instructions: u32,
    /// Peak stack below the caller's frame, bytes.
    pub stack: u32,
}

/// What kind of call is measured (the profile is split by it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// One stance's cone.
    Cone,
    /// A solve from given cone rows.
    Solve,
    /// The cones and a solve in one call.
    EndToEnd,
}

// Read by the target's profile build only.
#[cfg_attr(not(all(target_os = "none", feature = "profile")), allow(dead_code))]
impl Call {
    /// Every kind, in the order of their numbers.
    pub const ALL: [Call; 3] = [Call::Cone, Call::Solve, Call::EndToEnd];

    /// The name a profile gives it.
    pub const fn name(self) -> &'static str {
        match self {
            Call::Cone => "cone",
            Call::Solve => "solve",
            Call::EndToEnd => "end_to_end",
        }
    }
}

/// Runs a call and says what it cost (nothing on the host).
pub trait Meter {
    /// `f()`, a call of kind `call`, with its figures where they can be
    /// measured.
    fn measure<R>(&mut self, call: Call, f: impl FnOnce() -> R) -> (R, Option<Figures>);
}

/// Where lines go (semihosting on the target, stdout on the host).
pub trait Out {
    /// One line.
    fn line(&mut self, args: fmt::Arguments<'_>);
}

/// Everything the cases run in: a firmware keeps these in `static`s.
pub struct Memory {
    /// The solver's workspace.
    pub workspace: Workspace,
    /// The double description's rays.
    pub rays: ConeWorkspace<R, RAYS>,
    /// One cone per phase.
    pub cones: [HalfSpaces<R, CONE_ROWS>; MAX_PHASES],
    /// A C ABI solver's memory.
    pub c_solver: c_abi::SolverMemory,
    /// The random stances' cone rows, a phase each (`stances.rs`).
    pub stance_rows: [[[R; 6]; CONE_ROWS]; 3],
    /// The double description with the C library's capacity, and a cone,
    /// for the random stances' statistics.
    pub stance_rays: ConeWorkspace<R, { croc_ffi::CROC_MAX_RAYS }>,
    pub stance_cone: HalfSpaces<R, CONE_ROWS>,
}

impl Memory {
    /// Empty.
    pub const fn new() -> Self {
        const EMPTY: HalfSpaces<R, CONE_ROWS> = HalfSpaces::new();
        Memory {
            workspace: Workspace::new(),
            rays: ConeWorkspace::new(),
            cones: [EMPTY; MAX_PHASES],
            c_solver: c_abi::SolverMemory::uninit(),
            stance_rows: [[[0.0; 6]; CONE_ROWS]; 3],
            stance_rays: ConeWorkspace::new(),
            stance_cone: HalfSpaces::new(),
        }
    }
}

/// Zeros for the cones' right-hand sides (contact cones have `h = 0`).
static ZEROS: [R; CONE_ROWS] = [0.0; CONE_ROWS];

/// How a case is posed: as its scenario says, or in the firmware example's
/// configuration (`croc-ffi/firmware`: no cost, no kinematics).
#[derive(Clone, Copy)]
struct Setup<'a> {
    label: &'a str,
    cost: Cost<R>,
    kinematics: bool,
    /// `Settings::rows_on_demand`.
    rows_on_demand: bool,
}

/// The phases of `case` on `cones` (the first `case.phases.len()` in use).
fn phases_of<'c>(
    case: &'c Case,
    cones: &'c [HalfSpaces<R, CONE_ROWS>; MAX_PHASES],
    setup: Setup<'_>,
) -> [Phase<'c, R>; MAX_PHASES] {
    core::array::from_fn(|p| {
        let rows = cones.get(p).map_or(&[][..], |c| c.rows());
        let phase = case.phases.get(p);
        Phase {
            support: match phase {
                Some(ph) if !ph.contacts.is_empty() => Support::Contact(WrenchCone {
                    h_rows: rows,
                    h_rhs: ZEROS.get(..rows.len()).unwrap_or(&[]),
                }),
                _ => Support::Flight,
            },
            kinematics: phase.and_then(|ph| ph.kinematics.filter(|_| setup.kinematics)),
        }
    })
}

/// The problem of `case` over `phases`.
fn problem_of<'p, V>(
    case: &Case,
    variant: V,
    phases: &'p [Phase<'p, R>],
    setup: Setup<'_>,
) -> Problem<'p, R, V> {
    Problem {
        mass: case.mass,
        gravity: case.gravity,
        kind: case.kind,
        variant,
        phases: phases.get(..case.phases.len()).unwrap_or(&[]),
        start: case.start,
        goal: case.goal,
        formulation: case.formulation,
        cost: setup.cost,
        max_velocity: case.max_velocity,
        max_acceleration: case.max_acceleration,
        max_angular_momentum: None,
        max_angular_rate: None,
        margin: case.margin,
        region: None,
        settings: Settings {
            rows_on_demand: setup.rows_on_demand,
            ..Settings::new()
        },
    }
}

/// Every contact phase's cone into `cones`; false if one is refused.
fn compute_cones(
    case: &Case,
    rays: &mut ConeWorkspace<R, RAYS>,
    cones: &mut [HalfSpaces<R, CONE_ROWS>; MAX_PHASES],
) -> bool {
    case.phases
        .iter()
        .zip(cones.iter_mut())
        .all(|(phase, cone)| {
            phase.contacts.is_empty() || wrench_cone(phase.contacts, rays, cone).is_ok()
        })
}

/// FNV-1a over the bits of `values`: one number that differs when any bit
/// of a cone differs between the host and the target.
pub fn digest<'a>(values: impl Iterator<Item = &'a R>) -> u64 {
    values.fold(0xcbf2_9ce4_8422_2325, |h, v| {
        v.to_bits()
            .to_le_bytes()
            .iter()
            .fold(h, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3))
    })
}

/// Runs the cases and prints their answers and figures.
pub struct Runner<'m, M, O> {
    /// Where the cases run.
    pub memory: &'m mut Memory,
    /// How calls are measured.
    pub meter: M,
    /// Where lines go.
    pub out: O,
}

impl<M: Meter, O: Out> Runner<'_, M, O> {
    fn figure(&mut self, name: fmt::Arguments<'_>, figures: Option<Figures>) {
        if let Some(f) = figures {
            self.out.line(format_args!(
                "figure {name} instructions={} stack={}",
                f.instructions, f.stack
            ));
        }
    }

    /// Every phase's cone, each measured alone and printed (its rows as a
    /// digest of their bits); false if one is refused.
    fn cones(&mut self, case: &Case) -> bool {
        for (p, phase) in case.phases.iter().enumerate() {
            if phase.contacts.is_empty() {
                continue;
            }
            let Some(cone) = self.memory.cones.get_mut(p) else {
                return false;
            };
            let rays = &mut self.memory.rays;
            let (result, figures) = self.meter.measure(Call::Cone, || {
                wrench_cone(phase.contacts, rays, cone).is_ok()
            });
            if !result {
                self.out
                    .line(format_args!("cone {} phase={p} refused", case.name));
                return false;
            }
            self.out.line(format_args!(
                "cone {} phase={p} rows={} dimension={} digest={:016x}",
                case.name,
                cone.rows().len(),
                cone.dimension,
                digest(cone.rows().iter().flatten())
            ));
            self.figure(format_args!("cone/{}/phase{p}", case.name), figures);
        }
        true
    }

    /// Solves `case` at every candidate duration from the cones
    /// [`Self::cones`] left (figures `solve/...`), then at the first
    /// candidate with the cones computed in the same call
    /// (`end_to_end/...`: what a firmware given only contacts pays).
    fn solve_case<V: Variant + Copy>(&mut self, case: &Case, variant: V, setup: Setup<'_>) {
        let label = setup.label;
        for (k, durations) in case.durations.iter().enumerate() {
            let memory = &mut *self.memory;
            let phases = phases_of(case, &memory.cones, setup);
            let problem = problem_of(case, variant, &phases, setup);
            let workspace = &mut memory.workspace;
            let (answer, figures) = self.meter.measure(Call::Solve, || {
                solve(&problem, durations, workspace)
                    .map(|s| (s.status, s.y, s.rows, s.iterations))
                    .ok()
            });
            match answer {
                Some((status, y, rows, iterations)) => self.out.line(format_args!(
                    "answer {label} durations={k} {} y=[{:e}, {:e}, {:e}] bits=[{:08x} {:08x} {:08x}] rows={rows} iterations={iterations}",
                    status.name(),
                    y[0], y[1], y[2],
                    y[0].to_bits(), y[1].to_bits(), y[2].to_bits(),
                )),
                None => self
                    .out
                    .line(format_args!("answer {label} durations={k} input error")),
            }
            self.figure(format_args!("solve/{label}/{k}"), figures);
        }
        let Some(durations) = case.durations.first() else {
            return;
        };
        let memory = &mut *self.memory;
        let (status, figures) = self.meter.measure(Call::EndToEnd, || {
            if !compute_cones(case, &mut memory.rays, &mut memory.cones) {
                return None;
            }
            let phases = phases_of(case, &memory.cones, setup);
            let problem = problem_of(case, variant, &phases, setup);
            solve(&problem, durations, &mut memory.workspace)
                .ok()
                .map(|s| (s.status, s.y))
        });
        match status {
            Some((status, y)) => self.out.line(format_args!(
                "answer {label} end_to_end durations=0 {} bits=[{:08x} {:08x} {:08x}]",
                status.name(),
                y[0].to_bits(),
                y[1].to_bits(),
                y[2].to_bits(),
            )),
            None => self
                .out
                .line(format_args!("answer {label} end_to_end durations=0 error")),
        }
        self.figure(format_args!("end_to_end/{label}/0"), figures);
    }

    /// `case` through `croc_solve_best_*` over five candidates (its first
    /// durations scaled by 0.6 to 1.4), cold, warm (`warm_start`: each
    /// candidate from the one before) and warm with the contact rows formed
    /// on demand (`rows_on_demand`; `c_abi/search/{cold,warm,on_demand}/...`):
    /// the same winner and verdict, and the free point within the f32
    /// tolerance, or a `mismatch` line.
    fn searches(&mut self, case: &Case, variant: &str) {
        let mut inputs = c_abi::Inputs::new();
        let (Some(problem), Some(first)) = (inputs.pose(case, variant), case.durations.first())
        else {
            self.out
                .line(format_args!("answer {} search not posed", case.name));
            return;
        };
        let mut durations = [0.0; 5 * MAX_PHASES];
        let n = first.len().min(MAX_PHASES);
        for (k, scale) in [0.6, 0.8, 1.0, 1.2, 1.4].into_iter().enumerate() {
            for (d, given) in durations.iter_mut().skip(k * n).zip(first.iter().take(n)) {
                *d = *given * scale;
            }
        }
        let durations = durations.get(..5 * n).unwrap_or(&[]);
        let mut answers = [None, None, None];
        let ways = [
            ("cold", false, false),
            ("warm", true, false),
            ("on_demand", true, true),
        ];
        for (slot, (how, warm, on_demand)) in answers.iter_mut().zip(ways) {
            let posed = CrocProblem {
                warm_start: warm,
                rows_on_demand: on_demand,
                ..problem
            };
            let Some(solver) = c_abi::solver(&mut self.memory.c_solver) else {
                continue;
            };
            let (answer, figures) = self.meter.measure(Call::EndToEnd, || {
                c_abi::search(c_abi::croc_solve_best, solver, &posed, durations)
            });
            if let Ok((Ok((status, y, _, _)), winner)) = answer {
                self.out.line(format_args!(
                    "answer {} search/{how} winner={winner} status={status} bits=[{:08x} {:08x} {:08x}]",
                    case.name,
                    y[0].to_bits(),
                    y[1].to_bits(),
                    y[2].to_bits(),
                ));
                *slot = Some((status, y, winner));
            }
            self.figure(format_args!("c_abi/search/{how}/{}", case.name), figures);
        }
        let agree = match answers {
            [Some((sc, yc, wc)), Some((sw, yw, ww)), Some((sd, yd, wd))] => {
                let tolerance = croc_kernel::Real::TOLERANCE;
                let close = |y: [R; 3]| yc.iter().zip(y).all(|(a, b)| (*a - b).abs() <= tolerance);
                sc == sw && wc == ww && close(yw) && sc == sd && wc == wd && close(yd)
            }
            _ => false,
        };
        if !agree {
            self.out.line(format_args!(
                "mismatch search/{}: warm, cold and on demand disagree",
                case.name
            ));
        }
    }

    /// `case` at its first candidate through the C ABI (`c_abi/...`):
    /// contacts in, the variant by name; the status and free point must be
    /// the Rust call's (`end_to_end`) on both machines.
    fn through_c(&mut self, case: &Case, variant: &str) {
        let mut inputs = c_abi::Inputs::new();
        let (Some(solver), Some(problem), Some(durations)) = (
            c_abi::solver(&mut self.memory.c_solver),
            inputs.pose(case, variant),
            case.durations.first(),
        ) else {
            self.out
                .line(format_args!("answer {} c_abi not posed", case.name));
            return;
        };
        let (answer, figures) = self
            .meter
            .measure(Call::EndToEnd, || c_abi::solve(solver, &problem, durations));
        match answer {
            Some((status, y)) => self.out.line(format_args!(
                "answer {} c_abi durations=0 {} bits=[{:08x} {:08x} {:08x}]",
                case.name,
                // SAFETY: a static NUL-terminated string.
                unsafe { core::ffi::CStr::from_ptr(croc_ffi::croc_status_name(status)) }
                    .to_str()
                    .unwrap_or("?"),
                y[0].to_bits(),
                y[1].to_bits(),
                y[2].to_bits(),
            )),
            None => self
                .out
                .line(format_args!("answer {} c_abi error", case.name)),
        }
        self.figure(format_args!("c_abi/{}/0", case.name), figures);
    }

    /// `case` through the C ABI with each of [`c_abi::REFUSALS`]: the
    /// error's code and name (`answer ... refused`, equal on both
    /// machines) and what finding it cost (`c_abi/refused/...`).
    fn refusals(&mut self, case: &Case, variant: &str) {
        for (name, edit) in c_abi::REFUSALS {
            let mut inputs = c_abi::Inputs::new();
            let mut durations = [0.0; MAX_PHASES];
            for (d, given) in durations
                .iter_mut()
                .zip(case.durations.first().copied().unwrap_or(&[]))
            {
                *d = *given;
            }
            let (Some(solver), Some(problem)) = (
                c_abi::solver(&mut self.memory.c_solver),
                inputs.pose_edited(case, variant, edit, &mut durations),
            ) else {
                self.out.line(format_args!(
                    "answer {} refused/{name} not posed",
                    case.name
                ));
                continue;
            };
            let durations = durations.get(..problem.phase_count).unwrap_or(&[]);
            let (refused, figures) = self.meter.measure(Call::EndToEnd, || {
                c_abi::refusal(solver, &problem, durations)
            });
            match refused {
                Some((code, what)) => {
                    let len = what.iter().position(|b| *b == 0).unwrap_or(what.len());
                    let what = core::str::from_utf8(what.get(..len).unwrap_or(&[])).unwrap_or("?");
                    self.out.line(format_args!(
                        "answer {} refused/{name} code={code} what={what}",
                        case.name
                    ));
                }
                None => self
                    .out
                    .line(format_args!("answer {} refused/{name} accepted", case.name)),
            }
            self.figure(format_args!("c_abi/refused/{name}"), figures);
        }
    }

    /// One shipped scenario: its cones, its solves, end to end, through the
    /// C ABI; the walking step also in the firmware example's
    /// configuration, and with bad inputs.
    pub fn run<V: Variant + Copy>(&mut self, case: &Case, variant: V) {
        if !self.cones(case) {
            return;
        }
        let setup = Setup {
            label: case.name,
            cost: case.cost,
            kinematics: true,
            rows_on_demand: false,
        };
        self.solve_case(case, variant, setup);
        self.through_c(case, variant.info().name);
        if case.name == "walking_step" {
            let firmware = Setup {
                label: "walking_step_firmware",
                cost: Cost::None,
                kinematics: false,
                rows_on_demand: false,
            };
            self.solve_case(case, C0Dc0Dc1C1, firmware);
            // Its contact rows formed on demand (the margin is not asked).
            let on_demand = Setup {
                label: "walking_step_firmware_on_demand",
                rows_on_demand: true,
                ..firmware
            };
            self.solve_case(case, C0Dc0Dc1C1, on_demand);
            let scenario_on_demand = Setup {
                label: "walking_step_on_demand",
                rows_on_demand: true,
                ..setup
            };
            self.solve_case(case, variant, scenario_on_demand);
            self.refusals(case, variant.info().name);
            self.searches(case, variant.info().name);
        }
    }
}
