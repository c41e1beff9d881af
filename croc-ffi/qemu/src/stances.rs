//! Random stances through the C ABI, for the worst-case bounds of
//! `croc-ffi/qemu/bounds`: feet offset and tilted (given by a normal or a
//! rotation), point contacts on the ground and hands on a wall, one to
//! four contacts a phase, durations across their range, transitions
//! (a contact lifted and put down elsewhere) and zero-step captures, three
//! formulations and costs, kinematic rows or none.
//!
//! Each stance calls `croc_cone_*` on every contact phase, then for each
//! of three duration candidates `croc_solve_*` from those rows
//! (`CROC_SUPPORT_CONE_ROWS`) and from the contacts, then
//! `croc_solve_best_*` and `croc_solve_first_feasible_*` over the three,
//! each call measured. Their answers are printed (and compared bit for bit
//! with the host's by `run.sh`); answers that must agree (from rows and
//! from contacts, a search and the candidate it names) print a `mismatch`
//! line if they do not, which fails `run.sh`. On the target, a `work` line
//! per call gives what its bound reads (points, rays, rows, iterations)
//! beside what it cost.

use core::mem::MaybeUninit;

#[cfg(not(feature = "f64"))]
use croc_ffi::croc_cone_f32 as croc_cone;
#[cfg(feature = "f64")]
use croc_ffi::croc_cone_f64 as croc_cone;
use croc_ffi::{
    croc_variant_by_name, CrocContact, CrocError, CrocErrorInfo, CrocPhase, CrocProblem,
    CrocSolution, CrocState, CROC_COST_ACCELERATION, CROC_COST_DISTANCE, CROC_COST_NONE,
    CROC_FORMULATION_CONTINUOUS, CROC_FORMULATION_POINTS_PER_PHASE, CROC_FORMULATION_TIME_STEP,
    CROC_KIND_TRANSITION, CROC_KIND_ZERO_STEP, CROC_SUPPORT_CONE_ROWS, CROC_SUPPORT_CONTACTS,
};
use croc_kernel::cone::{wrench_cone, Contact, Orientation};

use crate::c_abi::{self, search, Answer, CrocSolverR, Search};
use crate::case::R;
use crate::run::{digest, Call, Figures, Meter, Out, Runner, CONE_ROWS};

/// Stances run: 300, of which more than 200 reach a solve (the others'
/// cones are more than `CROC_MAX_CONE_ROWS`, or their solves more than
/// `CROC_MAX_ROWS`: refused, within their bounds too); twice as many to
/// fit the bounds on.
#[cfg(not(feature = "fit"))]
pub const STANCES: usize = 300;
#[cfg(feature = "fit")]
pub const STANCES: usize = 600;

/// The seed of the stances `run.sh` checks; `--features fit` draws others
/// (those the bounds' constants are fitted on, `bounds.py fit`), so that
/// the check is on stances the constants have not seen.
#[cfg(not(feature = "fit"))]
const SEED: u64 = 0x5eed_2026_1224_0001;
#[cfg(feature = "fit")]
const SEED: u64 = 0x0f17_2026_1224_0002;

/// Duration candidates of each stance (`croc_solve_best_*`).
const CANDIDATES: usize = 3;

/// Contacts a phase holds at most here.
const MOST: usize = 4;

/// SplitMix64: the same numbers on the host and the target, from a seed
/// (written out because the image has no `rand`, and the draws must not
/// depend on a crate's version).
struct Draw(u64);

impl Draw {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[low, high)`, drawn in f64 and rounded once to `R`.
    fn range(&mut self, low: f64, high: f64) -> R {
        let unit = (self.next() >> 11) as f64 / (1u64 << 53) as f64;
        (low + (high - low) * unit) as R
    }

    /// Uniform in `0..n`.
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    /// True with probability `p`.
    fn chance(&mut self, p: f64) -> bool {
        wide(self.range(0.0, 1.0)) < p
    }
}

/// `x` in f64, exactly.
#[allow(clippy::useless_conversion)] // `R` is f64 in the f64 image
fn wide(x: R) -> f64 {
    f64::from(x)
}

/// `v / |v|`.
fn normalised(v: [R; 3]) -> [R; 3] {
    let n = croc_kernel::Real::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    [v[0] / n, v[1] / n, v[2] / n]
}

fn cross(a: [R; 3], b: [R; 3]) -> [R; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A unit normal within `tilt` radians of `axis` (a unit vector), in a
/// random direction.
fn tilted(draw: &mut Draw, axis: [R; 3], tilt: f64) -> [R; 3] {
    let side = if axis[2].abs() > 0.5 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let u = normalised(cross(axis, side));
    let v = cross(axis, u);
    let angle = draw.range(0.0, 2.0 * core::f64::consts::PI);
    let (s, c) = (libm::sin(wide(angle)) as R, libm::cos(wide(angle)) as R);
    let t = draw.range(0.0, libm::tan(tilt));
    normalised([
        axis[0] + t * (c * u[0] + s * v[0]),
        axis[1] + t * (c * u[1] + s * v[1]),
        axis[2] + t * (c * u[2] + s * v[2]),
    ])
}

/// A foot at `(x, y)`: offset by up to 3 cm (and 2 cm in height), flat or
/// (30% of the time) tilted by up to 15 degrees, given by its normal or, a third of the
/// time, by a rotation (its yaw drawn too).
fn foot(draw: &mut Draw, x: R, y: R) -> Contact<'static, R> {
    let position = [
        x + draw.range(-0.03, 0.03),
        y + draw.range(-0.03, 0.03),
        draw.range(-0.02, 0.02),
    ];
    let up = [0.0, 0.0, 1.0];
    let normal = if draw.chance(0.3) {
        tilted(draw, up, 15f64.to_radians())
    } else {
        up
    };
    let (length, width, mu) = (
        draw.range(0.16, 0.24),
        draw.range(0.09, 0.15),
        draw.range(0.3, 0.9),
    );
    let orientation = if draw.chance(0.33) {
        // Columns: the length axis (yawed), the width axis, the normal.
        let yaw = wide(draw.range(-0.3, 0.3));
        let heading = [libm::cos(yaw) as R, libm::sin(yaw) as R, 0.0];
        let width_axis = normalised(cross(normal, heading));
        let length_axis = cross(width_axis, normal);
        Orientation::Rotation(core::array::from_fn(|i| {
            [length_axis[i], width_axis[i], normal[i]]
        }))
    } else {
        Orientation::Normal(normal)
    };
    Contact::Rectangle {
        center: position,
        orientation,
        length,
        width,
        mu,
    }
}

/// A point contact: a quadruped's foot on the ground near `(x, y)`
/// (normal within 30 degrees of up), or a hand on a wall 0.35-0.5 m to a
/// side at shoulder height (normal within 20 degrees of horizontal,
/// towards the robot).
fn point(draw: &mut Draw, x: R, y: R) -> Contact<'static, R> {
    let mu = draw.range(0.3, 0.9);
    let (position, normal) = if draw.chance(0.6) {
        let p = [
            x + draw.range(-0.05, 0.05),
            y + draw.range(-0.05, 0.05),
            draw.range(-0.02, 0.02),
        ];
        (p, tilted(draw, [0.0, 0.0, 1.0], 30f64.to_radians()))
    } else {
        let side: R = if draw.chance(0.5) { 1.0 } else { -1.0 };
        let p = [
            x + draw.range(-0.2, 0.2),
            side * draw.range(0.35, 0.5),
            draw.range(0.8, 1.2),
        ];
        (p, tilted(draw, [0.0, -side, 0.0], 20f64.to_radians()))
    };
    Contact::Point {
        position,
        normal,
        mu,
    }
}

/// Where a contact is: a point's position, a rectangle's centre.
fn place<'c>(c: &'c mut Contact<'static, R>) -> Option<&'c mut [R; 3]> {
    match c {
        Contact::Point { position, .. } => Some(position),
        Contact::Rectangle { center, .. } => Some(center),
        Contact::Points { .. } => None,
    }
}

/// One random stance: its phases' contacts and the problem's numbers.
struct Stance {
    /// Each phase's contacts (the first `counts[p]`).
    kernel: [[Contact<'static, R>; MOST]; 3],
    /// The same as a C caller gives them.
    contacts: [[CrocContact<R>; MOST]; 3],
    counts: [usize; 3],
    phases: usize,
    kind: u32,
    variant: &'static str,
    cost: u32,
    formulation: u32,
    points_per_phase: usize,
    time_step: R,
    /// Kinematic rows (the CoM's height) in every phase.
    kinematics: bool,
    /// Its contacts fitted C's slots.
    posed: bool,
    start: [R; 6],
    goal: [R; 3],
    durations: [R; 3],
}

/// An unused contact slot.
const NONE: Contact<'static, R> = Contact::Point {
    position: [0.0; 3],
    normal: [0.0; 3],
    mu: 0.0,
};

/// The horizontal centre of `contacts`' places, at `height` above them
/// (above the lowest: hands on a wall are above the CoM's height).
fn above(contacts: &[Contact<'static, R>], height: R) -> [R; 3] {
    let n = contacts.len().max(1) as R;
    let mut c = [0.0; 3];
    let mut lowest: R = 0.05;
    for mut k in contacts.iter().copied() {
        if let Some(p) = place(&mut k) {
            for (ci, pi) in c.iter_mut().zip(p.iter()) {
                *ci += *pi / n;
            }
            lowest = lowest.min(p[2]);
        }
    }
    c[2] = lowest + height;
    c
}

impl Stance {
    /// A stance of 1-4 contacts: a quarter of them zero-step captures on
    /// it, the others transitions that lift one contact (of 2-4) and put
    /// it down 0.15-0.4 m ahead.
    fn draw(draw: &mut Draw) -> Self {
        let capture = draw.chance(0.25);
        // Two contacts half the time, three or four the others.
        let count = match draw.below(10) {
            _ if capture => 1 + draw.below(4),
            0..=4 => 2,
            5..=7 => 3,
            _ => 4,
        };
        // Two feet (or points) at y = +-0.1, and for a third and fourth
        // contact points behind them or hands on a wall.
        let places: [(R, R); MOST] = [(0.0, 0.1), (0.0, -0.1), (-0.3, 0.1), (-0.3, -0.1)];
        let mut first = [NONE; MOST];
        for (k, (slot, &(x, y))) in first.iter_mut().zip(&places).take(count).enumerate() {
            *slot = if k < 2 && draw.chance(0.75) {
                foot(draw, x, y)
            } else {
                point(draw, x, y)
            };
        }
        let height = draw.range(0.75, 0.9);
        let start_c = above(first.get(..count).unwrap_or(&[]), height);
        // Continuous half the time, else sampled by count or by time step.
        let formulation = match draw.below(4) {
            0 => CROC_FORMULATION_POINTS_PER_PHASE,
            1 => CROC_FORMULATION_TIME_STEP,
            _ => CROC_FORMULATION_CONTINUOUS,
        };
        let mut stance = Stance {
            kernel: [first, [NONE; MOST], [NONE; MOST]],
            contacts: [[c_abi::NO_CONTACT; MOST]; 3],
            counts: [count, 0, 0],
            phases: 1,
            kind: CROC_KIND_ZERO_STEP,
            variant: "c0_dc0_dc1_ddc1",
            cost: [CROC_COST_NONE, CROC_COST_ACCELERATION, CROC_COST_DISTANCE]
                .get(draw.below(3))
                .copied()
                .unwrap_or(CROC_COST_NONE),
            formulation,
            points_per_phase: 4 + draw.below(12),
            time_step: draw.range(0.1, 0.3),
            // The CoM's height kept within 0.6-0.95 m in 30% of them.
            kinematics: draw.chance(0.3),
            posed: false,
            start: [start_c[0], start_c[1], start_c[2], 0.0, 0.0, 0.0],
            goal: start_c,
            durations: [draw.range(0.2, 1.5), 0.0, 0.0],
        };
        if capture {
            let speed = draw.range(0.0, 0.6);
            let angle = wide(draw.range(0.0, 2.0 * core::f64::consts::PI));
            stance.start[3] = speed * libm::cos(angle) as R;
            stance.start[4] = speed * libm::sin(angle) as R;
            return stance.in_c();
        }
        // The lifted contact, and where it lands.
        let lifted = draw.below(count);
        let step = draw.range(0.15, 0.4);
        let mut landed = first.get(lifted).copied().unwrap_or(NONE);
        if let Some(p) = place(&mut landed) {
            p[0] += step;
        }
        let mut middle = [NONE; MOST];
        let mut k = 0;
        for (i, c) in first.iter().enumerate().take(count) {
            if i != lifted {
                if let Some(slot) = middle.get_mut(k) {
                    *slot = *c;
                }
                k += 1;
            }
        }
        let mut last = middle;
        if let Some(slot) = last.get_mut(count - 1) {
            *slot = landed;
        }
        stance.kernel = [first, middle, last];
        stance.counts = [count, count - 1, count];
        stance.phases = 3;
        stance.kind = CROC_KIND_TRANSITION;
        // The walking step's variant, or the firmware example's (fewer
        // control points: fewer rows).
        stance.variant = if draw.chance(0.5) {
            "c0_dc0_ddc0_ddc1_dc1_c1"
        } else {
            "c0_dc0_dc1_c1"
        };
        stance.goal = above(last.get(..count).unwrap_or(&[]), height);
        stance.durations = [
            draw.range(0.2, 1.2),
            draw.range(0.2, 1.2),
            draw.range(0.2, 1.2),
        ];
        stance.in_c()
    }

    /// With its contacts written as a C caller gives them.
    fn in_c(mut self) -> Self {
        self.posed = true;
        for ((kernel, c), count) in self.kernel.iter().zip(&mut self.contacts).zip(self.counts) {
            let listed = kernel.get(..count).unwrap_or(&[]);
            self.posed &= c_abi::c_contacts(listed, c) == Some(count);
        }
        self
    }

    /// Phase `p`'s contacts as the kernel takes them.
    fn kernel_contacts(&self, p: usize) -> &[Contact<'static, R>] {
        let count = self.counts.get(p).copied().unwrap_or(0);
        self.kernel
            .get(p)
            .and_then(|c| c.get(..count))
            .unwrap_or(&[])
    }

    fn phase_contacts(&self, p: usize) -> &[CrocContact<R>] {
        let count = self.counts.get(p).copied().unwrap_or(0);
        self.contacts
            .get(p)
            .and_then(|c| c.get(..count))
            .unwrap_or(&[])
    }

    /// The C problem over `phases`.
    fn problem(&self, phases: &[CrocPhase<R>; 3]) -> Option<CrocProblem<R>> {
        let mut name = [0u8; 32];
        name.get_mut(..self.variant.len())?
            .copy_from_slice(self.variant.as_bytes());
        // SAFETY: `name` is NUL-terminated.
        let variant = u32::try_from(unsafe { croc_variant_by_name(name.as_ptr().cast()) }).ok()?;
        let [x, y, z, vx, vy, vz] = self.start;
        Some(CrocProblem {
            mass: 50.0,
            gravity: [0.0, 0.0, -9.81],
            kind: self.kind,
            variant,
            phases: phases.as_ptr(),
            phase_count: self.phases,
            start: CrocState {
                c: [x, y, z],
                dc: [vx, vy, vz],
                ..CrocState::default()
            },
            goal: CrocState {
                c: self.goal,
                ..CrocState::default()
            },
            formulation: self.formulation,
            points_per_phase: self.points_per_phase,
            time_step: self.time_step,
            cost: self.cost,
            ..CrocProblem::default()
        })
    }
}

/// A phase given by its contacts.
fn by_contacts(contacts: &[CrocContact<R>]) -> CrocPhase<R> {
    CrocPhase {
        support: CROC_SUPPORT_CONTACTS,
        contacts: contacts.as_ptr(),
        contact_count: contacts.len(),
        ..c_abi::NO_PHASE
    }
}

/// The points a contact has (a rectangle its corners).
fn points(c: &Contact<'_, R>) -> usize {
    match c {
        Contact::Point { .. } => 1,
        Contact::Points { points, .. } => points.len(),
        Contact::Rectangle { .. } => 4,
    }
}

/// The kinematic rows of a stance that has them: the CoM's height between
/// 0.6 and 0.95 m.
static KINEMATIC_ROWS: [[R; 3]; 2] = [[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]];
static KINEMATIC_RHS: [R; 2] = [0.95, -0.6];

/// Zero right-hand sides of the cone rows.
static ZEROS: [R; CONE_ROWS] = [0.0; CONE_ROWS];

/// The same answer, bit for bit (`==` would take -0 for 0).
fn same(a: &Answer, b: &Answer) -> bool {
    match (a, b) {
        (Ok((sa, ya, ra, ia)), Ok((sb, yb, rb, ib))) => {
            sa == sb
                && ra == rb
                && ia == ib
                && ya.iter().zip(yb).all(|(x, y)| x.to_bits() == y.to_bits())
        }
        (Err(a), Err(b)) => a == b,
        _ => false,
    }
}

fn solve(solver: &mut CrocSolverR, problem: &CrocProblem<R>, durations: &[R]) -> Answer {
    let mut out = MaybeUninit::<CrocSolution<R>>::uninit();
    let mut error = MaybeUninit::<CrocErrorInfo>::uninit();
    // SAFETY: every pointer is valid for what it describes, `durations`
    // for one duration per phase.
    let code = unsafe {
        c_abi::croc_solve(
            solver,
            problem,
            durations.as_ptr(),
            out.as_mut_ptr(),
            error.as_mut_ptr(),
        )
    };
    if code != CrocError::Ok {
        return Err(code as u32);
    }
    // SAFETY: written by a successful solve.
    let out = unsafe { out.assume_init() };
    Ok((out.status, out.y, out.rows, out.iterations))
}

/// A call's `work` line: what its bound reads, and what it cost.
fn work(out: &mut impl Out, line: core::fmt::Arguments<'_>, figures: Option<Figures>) {
    if let Some(f) = figures {
        out.line(format_args!(
            "work {line} instructions={} stack={}",
            f.instructions, f.stack
        ));
    }
}

/// What a solve's bound reads: its rows and iterations (none when it was
/// refused before the rows were laid out), and its error code (0: none).
fn counts(answer: Answer) -> (u32, u32, u32) {
    match answer {
        Ok((_, _, rows, iterations)) => (rows, iterations, 0),
        Err(code) => (0, 0, code),
    }
}

/// A solve's `answer` line.
fn answer(out: &mut impl Out, i: usize, from: core::fmt::Arguments<'_>, answer: Answer) {
    match answer {
        Ok((status, y, rows, iterations)) => out.line(format_args!(
            "answer stance/{i} {from} status={status} bits=[{:08x} {:08x} {:08x}] rows={rows} iterations={iterations}",
            y[0].to_bits(), y[1].to_bits(), y[2].to_bits(),
        )),
        Err(code) => out.line(format_args!("answer stance/{i} {from} error={code}")),
    }
}

/// A line that fails the run (`run.sh` looks for them): two answers that
/// must be equal are not.
fn mismatch(out: &mut impl Out, i: usize, what: core::fmt::Arguments<'_>) {
    out.line(format_args!("mismatch stance/{i} {what}"));
}

impl<M: Meter, O: Out> Runner<'_, M, O> {
    /// The random stances: every phase's cone through `croc_cone_*`, each
    /// candidate's solve from those rows and from the contacts (the same
    /// answer, bit for bit), and the searches over the candidates
    /// (`croc_solve_best_*`, `croc_solve_first_feasible_*`: the answer of
    /// the candidate they name).
    pub fn stances(&mut self) {
        let mut draw = Draw(SEED);
        for i in 0..STANCES {
            let stance = Stance::draw(&mut draw);
            if !stance.posed {
                mismatch(&mut self.out, i, format_args!("not posed in C"));
                continue;
            }
            let Some(solver) = c_abi::solver(&mut self.memory.c_solver) else {
                mismatch(&mut self.out, i, format_args!("no solver"));
                return;
            };
            // Each phase's cone through C, measured, into the stance rows.
            let mut cones = [0usize; 3];
            let mut refused = false;
            for (p, cone) in cones.iter_mut().enumerate().take(stance.phases) {
                let contacts = stance.phase_contacts(p);
                let Some(out) = self.memory.stance_rows.get_mut(p) else {
                    return;
                };
                let (code, figures) = self.meter.measure(Call::Cone, || {
                    let mut error = MaybeUninit::<CrocErrorInfo>::uninit();
                    // SAFETY: `contacts`, `out` and `cone` are valid for
                    // what they describe.
                    unsafe {
                        croc_cone(
                            solver,
                            contacts.as_ptr(),
                            contacts.len(),
                            out.as_mut_ptr(),
                            out.len(),
                            cone,
                            error.as_mut_ptr(),
                        )
                    }
                });
                // What the bound reads: the points, and the rays the double
                // description held at most (0: the closed form), from the
                // kernel's own cone of the same contacts with the C
                // library's capacity (not measured; its peak is known when
                // the cone is too large for its rows too).
                let stats = &mut self.memory.stance_cone;
                let _ = wrench_cone(
                    stance.kernel_contacts(p),
                    &mut self.memory.stance_rays,
                    stats,
                );
                let peak = stats.peak_rays;
                let points: usize = stance.kernel_contacts(p).iter().map(points).sum();
                let code = code as u32;
                let count = *cone;
                work(
                    &mut self.out,
                    format_args!(
                        "cone stance={i} phase={p} points={points} rays={peak} rows={count} error={code}"
                    ),
                    figures,
                );
                if code != 0 {
                    self.out
                        .line(format_args!("answer stance/{i} cone{p} error={code}"));
                    refused = true;
                    break;
                }
                let digest = digest(out.get(..count).unwrap_or(&[]).iter().flatten());
                self.out.line(format_args!(
                    "answer stance/{i} cone{p} rows={count} digest={digest:016x}"
                ));
            }
            if refused {
                continue;
            }
            // The candidates: the stance's durations, and 0.7 and 1.4 times them.
            let phases_n = stance.phases;
            let mut candidates = [0.0 as R; 3 * CANDIDATES];
            for (k, factor) in [1.0, 0.7, 1.4].into_iter().enumerate() {
                for (p, d) in stance.durations.iter().take(phases_n).enumerate() {
                    if let Some(slot) = candidates.get_mut(k * phases_n + p) {
                        *slot = *d * factor;
                    }
                }
            }
            let candidate = |k: usize| {
                candidates
                    .get(k * phases_n..(k + 1) * phases_n)
                    .unwrap_or(&[])
            };
            let kinematics = |phase: CrocPhase<R>| {
                if stance.kinematics {
                    CrocPhase {
                        kinematic_rows: KINEMATIC_ROWS.as_ptr(),
                        kinematic_rhs: KINEMATIC_RHS.as_ptr(),
                        kinematic_count: KINEMATIC_ROWS.len(),
                        ..phase
                    }
                } else {
                    phase
                }
            };
            let rows = &self.memory.stance_rows;
            let phases: [CrocPhase<R>; 3] = core::array::from_fn(|p| {
                let count = cones.get(p).copied().unwrap_or(0);
                let rows = rows.get(p).and_then(|r| r.get(..count)).unwrap_or(&[]);
                kinematics(CrocPhase {
                    support: CROC_SUPPORT_CONE_ROWS,
                    cone_rows: rows.as_ptr(),
                    cone_rhs: ZEROS.as_ptr(),
                    cone_count: count,
                    ..c_abi::NO_PHASE
                })
            });
            let phases_by_contacts: [CrocPhase<R>; 3] =
                core::array::from_fn(|p| kinematics(by_contacts(stance.phase_contacts(p))));
            let (Some(from_rows_problem), Some(problem)) =
                (stance.problem(&phases), stance.problem(&phases_by_contacts))
            else {
                return;
            };
            // A cone of every wrench (no rows) is refused as rows
            // (`cone_count`), not from the contacts.
            let every_wrench = cones.iter().take(phases_n).any(|c| *c == 0);
            let mut answers = [Err(0); CANDIDATES];
            for (k, kept) in answers.iter_mut().enumerate() {
                let durations = candidate(k);
                let (from_rows, figures) = self
                    .meter
                    .measure(Call::Solve, || solve(solver, &from_rows_problem, durations));
                answer(&mut self.out, i, format_args!("rows/{k}"), from_rows);
                let (rows_used, iterations, code) = counts(from_rows);
                work(
                    &mut self.out,
                    format_args!(
                        "solve_rows stance={i} candidate={k} phases={phases_n} rows={rows_used} iterations={iterations} error={code}"
                    ),
                    figures,
                );
                let (from_contacts, figures) = self
                    .meter
                    .measure(Call::EndToEnd, || solve(solver, &problem, durations));
                answer(
                    &mut self.out,
                    i,
                    format_args!("contacts/{k}"),
                    from_contacts,
                );
                if !every_wrench && !same(&from_contacts, &from_rows) {
                    mismatch(
                        &mut self.out,
                        i,
                        format_args!("candidate {k}: from rows and from contacts"),
                    );
                }
                let (rows_used, iterations, code) = counts(from_contacts);
                work(
                    &mut self.out,
                    format_args!(
                        "solve_contacts stance={i} candidate={k} phases={phases_n} rows={rows_used} iterations={iterations} error={code}"
                    ),
                    figures,
                );
                *kept = from_contacts;
            }
            // The searches, from the contacts: each answers as the
            // candidate it names (the last one tried when none is
            // feasible: all three for the best, the first feasible's).
            let all = candidates.get(..CANDIDATES * phases_n).unwrap_or(&[]);
            for (name, entry, call) in [
                ("best", "solve_best", c_abi::croc_solve_best as Search),
                (
                    "first",
                    "solve_first",
                    c_abi::croc_solve_first_feasible as Search,
                ),
            ] {
                let (found, figures) = self
                    .meter
                    .measure(Call::EndToEnd, || search(call, solver, &problem, all));
                let code = match found {
                    Ok((found, winner)) => {
                        answer(
                            &mut self.out,
                            i,
                            format_args!("{name} winner={winner}"),
                            found,
                        );
                        let named = usize::try_from(winner).unwrap_or(CANDIDATES - 1);
                        if !answers.get(named).is_some_and(|a| same(a, &found)) {
                            mismatch(
                                &mut self.out,
                                i,
                                format_args!("{name}: not candidate {named}'s answer"),
                            );
                        }
                        0
                    }
                    Err(code) => {
                        self.out
                            .line(format_args!("answer stance/{i} {name} error={code}"));
                        code
                    }
                };
                work(
                    &mut self.out,
                    format_args!("{entry} stance={i} candidates={CANDIDATES} error={code}"),
                    figures,
                );
            }
        }
    }
}
