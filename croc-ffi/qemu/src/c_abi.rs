//! The cases through the C ABI (`croc_solve_f32`, or `croc_solve_f64` in
//! the f64 image), as a C firmware calls
//! it: contacts in, the cones computed inside, the variant chosen by name
//! at run time.

use core::mem::MaybeUninit;

#[cfg(not(feature = "f64"))]
pub(crate) use croc_ffi::{
    croc_solve_best_f32 as croc_solve_best, croc_solve_f32 as croc_solve,
    croc_solve_first_feasible_f32 as croc_solve_first_feasible,
    croc_solver_init_f32 as croc_solver_init, CrocSolverF32 as CrocSolverR,
};
#[cfg(feature = "f64")]
pub(crate) use croc_ffi::{
    croc_solve_best_f64 as croc_solve_best, croc_solve_f64 as croc_solve,
    croc_solve_first_feasible_f64 as croc_solve_first_feasible,
    croc_solver_init_f64 as croc_solver_init, CrocSolverF64 as CrocSolverR,
};
use croc_ffi::{
    croc_variant_by_name, CrocContact, CrocError, CrocErrorInfo, CrocPhase, CrocProblem,
    CrocSolution, CrocState, CROC_CONTACT_POINT, CROC_CONTACT_RECTANGLE,
    CROC_CONTACT_RECTANGLE_ROTATED, CROC_COST_ACCELERATION, CROC_COST_DISTANCE, CROC_COST_NONE,
    CROC_KIND_ONE_STEP, CROC_KIND_TRANSITION, CROC_KIND_ZERO_STEP, CROC_MAX_CONTACTS,
    CROC_SUPPORT_CONE_ROWS, CROC_SUPPORT_CONTACTS, CROC_SUPPORT_FLIGHT,
};
use croc_kernel::cone::{Contact, Orientation};
use croc_kernel::problem::{Cost, Formulation, ProblemKind, State, MAX_PHASES};

use crate::case::{Case, R};

#[cfg(not(feature = "f64"))]
use croc_ffi::CROC_SOLVER_BYTES_F32 as SOLVER_BYTES;
#[cfg(feature = "f64")]
use croc_ffi::CROC_SOLVER_BYTES_F64 as SOLVER_BYTES;

/// A C solver's memory, as a C firmware declares it: the build's
/// `CROC_SOLVER_BYTES_*` bytes, aligned to `CROC_SOLVER_ALIGN` (16).
#[repr(C, align(16))]
pub struct SolverMemory([MaybeUninit<u8>; SOLVER_BYTES]);

const _: () = assert!(core::mem::align_of::<SolverMemory>() == croc_ffi::CROC_SOLVER_ALIGN);

impl SolverMemory {
    /// Not yet laid out.
    pub const fn uninit() -> Self {
        SolverMemory([MaybeUninit::uninit(); SOLVER_BYTES])
    }
}

/// An unused contact slot.
pub const NO_CONTACT: CrocContact<R> = CrocContact {
    kind: CROC_CONTACT_POINT,
    position: [0.0; 3],
    normal: [0.0; 3],
    rotation: [[0.0; 3]; 3],
    length: 0.0,
    width: 0.0,
    mu: 0.0,
};

/// An unused phase slot.
pub const NO_PHASE: CrocPhase<R> = CrocPhase {
    support: CROC_SUPPORT_FLIGHT,
    contacts: core::ptr::null(),
    contact_count: 0,
    cone_rows: core::ptr::null(),
    cone_rhs: core::ptr::null(),
    cone_count: 0,
    kinematic_rows: core::ptr::null(),
    kinematic_rhs: core::ptr::null(),
    kinematic_count: 0,
};

/// The C problem of `case`, its phases and contacts in `phases` and
/// `contacts`; `None` for what the cases here do not pose through C.
fn problem<'a>(
    case: &Case,
    variant: &str,
    phases: &'a mut [CrocPhase<R>; MAX_PHASES],
    contacts: &'a mut [[CrocContact<R>; CROC_MAX_CONTACTS]; MAX_PHASES],
) -> Option<CrocProblem<R>> {
    // The name, NUL-terminated.
    let mut name = [0u8; 64];
    if variant.len() >= name.len() {
        return None;
    }
    name.get_mut(..variant.len())?
        .copy_from_slice(variant.as_bytes());
    // SAFETY: `name` is NUL-terminated (its last bytes stay zero).
    let id = unsafe { croc_variant_by_name(name.as_ptr().cast()) };
    let variant = u32::try_from(id).ok()?;
    for ((phase, slots), spec) in phases.iter_mut().zip(contacts.iter_mut()).zip(case.phases) {
        let count = c_contacts(spec.contacts, slots)?;
        let (rows, rhs, kinematic_count) = spec
            .kinematics
            .map_or((core::ptr::null(), core::ptr::null(), 0), |k| {
                (k.rows.as_ptr(), k.rhs.as_ptr(), k.rows.len())
            });
        *phase = CrocPhase {
            support: if count == 0 {
                CROC_SUPPORT_FLIGHT
            } else {
                CROC_SUPPORT_CONTACTS
            },
            contacts: slots.as_ptr(),
            contact_count: count,
            cone_rows: core::ptr::null(),
            cone_rhs: core::ptr::null(),
            cone_count: 0,
            kinematic_rows: rows,
            kinematic_rhs: rhs,
            kinematic_count,
        };
    }
    let state = |s: &State<R>| CrocState {
        c: s.c,
        dc: s.dc,
        ddc: s.ddc,
        dddc: s.dddc,
        l: s.l,
    };
    let cost = match case.cost {
        Cost::None => CROC_COST_NONE,
        Cost::Acceleration => CROC_COST_ACCELERATION,
        Cost::Distance => CROC_COST_DISTANCE,
        _ => return None,
    };
    if case.formulation != Formulation::Continuous
        || case.max_velocity.is_some()
        || case.max_acceleration.is_some()
    {
        return None;
    }
    Some(CrocProblem {
        mass: case.mass,
        gravity: case.gravity,
        kind: match case.kind {
            ProblemKind::Transition => CROC_KIND_TRANSITION,
            ProblemKind::ZeroStep => CROC_KIND_ZERO_STEP,
            ProblemKind::OneStep => CROC_KIND_ONE_STEP,
        },
        variant,
        phases: phases.as_ptr(),
        phase_count: case.phases.len(),
        start: state(&case.start),
        goal: state(&case.goal),
        cost,
        margin: case.margin,
        ..CrocProblem::default()
    })
}

/// `contacts` as a C caller gives them, into `slots` (a kernel contact of
/// several points is one C contact each): how many, `None` past the slots.
pub fn c_contacts(contacts: &[Contact<'_, R>], slots: &mut [CrocContact<R>]) -> Option<usize> {
    let mut count = 0;
    for contact in contacts {
        let mut put = |c: CrocContact<R>| -> Option<()> {
            *slots.get_mut(count)? = c;
            count += 1;
            Some(())
        };
        match *contact {
            Contact::Point {
                position,
                normal,
                mu,
            } => put(CrocContact {
                position,
                normal,
                mu,
                ..NO_CONTACT
            })?,
            Contact::Points { points, normal, mu } => {
                for &position in points {
                    put(CrocContact {
                        position,
                        normal,
                        mu,
                        ..NO_CONTACT
                    })?;
                }
            }
            Contact::Rectangle {
                center,
                orientation,
                length,
                width,
                mu,
            } => {
                let (kind, normal, rotation) = match orientation {
                    Orientation::Normal(n) => (CROC_CONTACT_RECTANGLE, n, [[0.0; 3]; 3]),
                    Orientation::Rotation(r) => (CROC_CONTACT_RECTANGLE_ROTATED, [0.0; 3], r),
                };
                put(CrocContact {
                    kind,
                    position: center,
                    normal,
                    rotation,
                    length,
                    width,
                    mu,
                })?;
            }
        }
    }
    Some(count)
}

/// A C solver laid out in `memory` (once).
pub fn solver(memory: &mut SolverMemory) -> Option<&mut CrocSolverR> {
    // SAFETY: `memory` is valid for its size and aligned for a solver.
    let solver = unsafe { croc_solver_init(memory.0.as_mut_ptr().cast(), SOLVER_BYTES) };
    // SAFETY: a non-null result points into `memory`, borrowed mutably here.
    unsafe { solver.as_mut() }
}

/// What a C caller fills in before a solve: phases and their contacts.
pub struct Inputs {
    phases: [CrocPhase<R>; MAX_PHASES],
    contacts: [[CrocContact<R>; CROC_MAX_CONTACTS]; MAX_PHASES],
}

impl Inputs {
    /// Empty.
    pub fn new() -> Self {
        Inputs {
            phases: [NO_PHASE; MAX_PHASES],
            contacts: [[NO_CONTACT; CROC_MAX_CONTACTS]; MAX_PHASES],
        }
    }

    /// The C problem of `case` over the variant named `variant`, its
    /// phases here; `None` for what the cases do not pose through C.
    pub fn pose(&mut self, case: &Case, variant: &str) -> Option<CrocProblem<R>> {
        problem(case, variant, &mut self.phases, &mut self.contacts)
    }

    /// [`Self::pose`], then `edit` applied to the problem, its phases,
    /// their contacts and `durations`; the pointers to the phases and
    /// contacts taken again after it.
    pub fn pose_edited(
        &mut self,
        case: &Case,
        variant: &str,
        edit: Spoil,
        durations: &mut [R; MAX_PHASES],
    ) -> Option<CrocProblem<R>> {
        let mut problem = self.pose(case, variant)?;
        edit(Spoiled {
            problem: &mut problem,
            phases: &mut self.phases,
            contacts: &mut self.contacts,
            durations,
        });
        for (phase, slots) in self.phases.iter_mut().zip(&self.contacts) {
            phase.contacts = slots.as_ptr();
        }
        problem.phases = self.phases.as_ptr();
        Some(problem)
    }
}

/// `problem` at `durations` through `croc_solve_f32`: the error's code and
/// name (`None` when the call succeeded). Written out, not through
/// [`solve`]: what is measured is the call and this, nothing more.
pub fn refusal(
    solver: &mut CrocSolverR,
    problem: &CrocProblem<R>,
    durations: &[R],
) -> Option<(u32, [u8; 32])> {
    let mut out = MaybeUninit::<CrocSolution<R>>::uninit();
    let mut error = MaybeUninit::<CrocErrorInfo>::uninit();
    // SAFETY: every pointer is valid for what it describes.
    let code = unsafe {
        croc_solve(
            solver,
            problem,
            durations.as_ptr(),
            out.as_mut_ptr(),
            error.as_mut_ptr(),
        )
    };
    if code == CrocError::Ok {
        return None;
    }
    // SAFETY: a failed call wrote `error`.
    let error = unsafe { error.assume_init() };
    Some((code as u32, error.what.map(|c| c as u8)))
}

/// What an edit of a good problem may change.
pub struct Spoiled<'a> {
    pub problem: &'a mut CrocProblem<R>,
    pub phases: &'a mut [CrocPhase<R>; MAX_PHASES],
    pub contacts: &'a mut [[CrocContact<R>; CROC_MAX_CONTACTS]; MAX_PHASES],
    pub durations: &'a mut [R; MAX_PHASES],
}

/// One edit of a good problem.
pub type Spoil = fn(Spoiled<'_>);

/// Bad inputs a C firmware might pass, each one edit of a good problem
/// (and of its durations): every one must be refused before any cone is
/// computed (`c_abi/refused/...`, budgets of 2,000 instructions).
pub const REFUSALS: [(&str, Spoil); 16] = [
    ("mass", |s| s.problem.mass = R::NAN),
    ("gravity", |s| s.problem.gravity[2] = R::INFINITY),
    ("duration", |s| s.durations[1] = -0.5),
    ("variant", |s| s.problem.variant = 99),
    ("kind", |s| s.problem.kind = 7),
    ("formulation", |s| s.problem.formulation = 42),
    ("cost", |s| s.problem.cost = 99),
    ("margin", |s| s.problem.margin = -1.0),
    ("tolerance", |s| s.problem.tolerance = R::NAN),
    ("max_iterations", |s| s.problem.max_iterations = u32::MAX),
    ("start", |s| s.problem.start.dc[0] = R::NAN),
    ("support", |s| s.phases[2].support = 9),
    ("cone_count", |s| {
        s.phases[1].support = CROC_SUPPORT_CONE_ROWS;
        s.phases[1].cone_count = 0;
    }),
    // A contact of a kind there is not (the first phase's first).
    ("contact_kind", |s| s.contacts[0][0].kind = 77),
    // The first phase's first contact, and the last phase's last contact
    // (every other contact's fields checked first): its friction.
    ("contact_first", |s| s.contacts[0][0].mu = -0.5),
    ("contact", |s| {
        if let Some(last) = s.phases[2].contact_count.checked_sub(1) {
            s.contacts[2][last].mu = -0.5;
        }
    }),
];

/// `problem` at `durations` through `croc_solve_f32`, as a C firmware
/// calls it: the status and the free point, or `None` on an error.
pub fn solve(
    solver: &mut CrocSolverR,
    problem: &CrocProblem<R>,
    durations: &[R],
) -> Option<(u32, [R; 3])> {
    let mut out = MaybeUninit::<CrocSolution<R>>::uninit();
    let mut error = MaybeUninit::<CrocErrorInfo>::uninit();
    // SAFETY: every pointer is valid for what it describes, `durations`
    // for one duration per phase.
    let code = unsafe {
        croc_solve(
            solver,
            problem,
            durations.as_ptr(),
            out.as_mut_ptr(),
            error.as_mut_ptr(),
        )
    };
    if code != CrocError::Ok || durations.len() != problem.phase_count {
        return None;
    }
    // SAFETY: written by a successful solve.
    let out = unsafe { out.assume_init() };
    Some((out.status, out.y))
}

/// What a solve answered: the status, the free point, the rows and the
/// iterations; or the error's code.
pub(crate) type Answer = Result<(u32, [R; 3], u32, u32), u32>;

/// A search over duration candidates: `croc_solve_best_*` or
/// `croc_solve_first_feasible_*`.
pub(crate) type Search = unsafe extern "C" fn(
    *mut CrocSolverR,
    *const CrocProblem<R>,
    *const R,
    usize,
    *mut CrocSolution<R>,
    *mut i32,
    *mut CrocErrorInfo,
) -> CrocError;

/// `search` over `durations` (candidates one after another): the answer
/// (status, free point, rows, iterations) and the winner's index (-1:
/// none feasible).
pub(crate) fn search(
    search: Search,
    solver: &mut CrocSolverR,
    problem: &CrocProblem<R>,
    durations: &[R],
) -> Result<(Answer, i32), u32> {
    let mut out = MaybeUninit::<CrocSolution<R>>::uninit();
    let mut error = MaybeUninit::<CrocErrorInfo>::uninit();
    let mut winner = -1;
    let count = durations.len() / problem.phase_count.max(1);
    // SAFETY: every pointer is valid for what it describes, `durations`
    // for `count` candidates of one duration per phase.
    let code = unsafe {
        search(
            solver,
            problem,
            durations.as_ptr(),
            count,
            out.as_mut_ptr(),
            &mut winner,
            error.as_mut_ptr(),
        )
    };
    if code != CrocError::Ok {
        return Err(code as u32);
    }
    // SAFETY: written by a successful solve.
    let out = unsafe { out.assume_init() };
    Ok((Ok((out.status, out.y, out.rows, out.iterations)), winner))
}
