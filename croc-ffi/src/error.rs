//! What a call returned ([`CrocError`]) and, for bad input, which field
//! was wrong ([`CrocErrorInfo`]).

use core::ffi::c_char;

use croc_kernel::problem::{Field, ProblemError, StatePart};

/// What a call returned. `CROC_ERROR_OK` means the answer was written (its
/// `status` says feasible, infeasible, ...); any other code means bad input
/// or memory, named in the `CrocErrorInfo` the call filled, and nothing
/// else was written.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CrocError {
    /// Done: the answer is written.
    Ok = 0,
    /// A required pointer is null or misaligned for its type (or a count is
    /// positive with such a pointer).
    NullPointer = 1,
    /// The solver memory is too small or misaligned.
    Memory = 2,
    /// A `kind`, `support`, `formulation`, `cost` or variant id out of
    /// range, or a cost the phases cannot have (`"cost"`: the robust
    /// margin with no contact rows in any phase).
    BadChoice = 3,
    /// A NaN or infinite number.
    NonFinite = 4,
    /// A number outside the accepted range, or of the wrong sign.
    OutOfRange = 5,
    /// Counts that do not fit: phases, durations, samples, contacts.
    BadCount = 6,
    /// The variant does not fit the problem kind, the cost or the solver's
    /// layout (angular momentum or not).
    VariantMismatch = 7,
    /// The problem needs more rows than the solver holds.
    Capacity = 8,
    /// The contacts of a phase are invalid (duplicate points, zero normal,
    /// bad friction or size, not a rotation).
    BadContact = 9,
    /// A cone computation broke down or ran out of space.
    Cone = 10,
}

impl CrocError {
    /// Every code, in order (Rust only: not a C constant).
    ///
    /// cbindgen:ignore
    pub const ALL: [CrocError; 11] = [
        CrocError::Ok,
        CrocError::NullPointer,
        CrocError::Memory,
        CrocError::BadChoice,
        CrocError::NonFinite,
        CrocError::OutOfRange,
        CrocError::BadCount,
        CrocError::VariantMismatch,
        CrocError::Capacity,
        CrocError::BadContact,
        CrocError::Cone,
    ];

    /// The code's name as C spells the constant, lower case and without
    /// its prefix (`"ok"`, `"null_pointer"`, ...), NUL-terminated.
    pub const fn c_name(self) -> &'static core::ffi::CStr {
        match self {
            CrocError::Ok => c"ok",
            CrocError::NullPointer => c"null_pointer",
            CrocError::Memory => c"memory",
            CrocError::BadChoice => c"bad_choice",
            CrocError::NonFinite => c"non_finite",
            CrocError::OutOfRange => c"out_of_range",
            CrocError::BadCount => c"bad_count",
            CrocError::VariantMismatch => c"variant_mismatch",
            CrocError::Capacity => c"capacity",
            CrocError::BadContact => c"bad_contact",
            CrocError::Cone => c"cone",
        }
    }
}

/// The name of a `CrocError` code (`"ok"`, `"null_pointer"`, ...: the
/// constant's name, lower case, without `CROC_ERROR_`), NUL-terminated and
/// static; `"unknown"` for any other number. With
/// `CrocErrorInfo::what`, what a log line says about a failed call.
#[no_mangle]
pub extern "C" fn croc_error_name(code: u32) -> *const c_char {
    let name = match CrocError::ALL.iter().find(|e| **e as u32 == code) {
        Some(e) => e.c_name(),
        None => c"unknown",
    };
    name.as_ptr()
}

/// Which input an error is about.
///
/// `what` names it by its path in the C problem, NUL-terminated, as one of
/// the names below (`croc-ffi/tests/c_abi/names.rs` checks that every name the
/// library can write is listed here, and nothing else):
/// - a contact: `"phases[p].contacts[c]"` and the field at fault, `.mu`,
///   `.normal`, `.position`, `.rotation`, `.length` or `.width`;
///   nothing more for a non-finite number (`index` is `p * 256 + c`);
/// - a field of `CrocProblem*`: `"mass"`, `"gravity"`, `"margin"`,
///   `"max_velocity"`, `"max_acceleration"`, `"max_angular_momentum"`,
///   `"max_angular_rate"`, `"time_step"`, `"tolerance"`, `"end_target"`,
///   `"end_velocity"`, `"free_point"`, `"angular_weight"`, `"region_min"`,
///   `"region_max"`, `"region"` (`index`: the axis where `region_min` is
///   above `region_max`), `"max_iterations"` (past `CROC_MAX_ITERATIONS`),
///   `"start.c"`, `"start.dc"`, `"start.ddc"`, `"start.dddc"`, `"start.l"`,
///   `"goal.c"`, `"goal.dc"`, `"goal.ddc"`, `"goal.dddc"`, `"goal.l"`,
///   `"kind"`, `"variant"`, `"formulation"`, `"cost"`;
/// - per phase (`index`: the phase): `"support"`, `"contacts"` (a count
///   of 0 or past `CROC_MAX_CONTACTS`, or a null pointer),
///   `"contact.kind"`, `"cone_count"` (0 rows: a phase of cone rows with
///   none would constrain nothing), `"cone_rows"`, `"cone_rhs"`,
///   `"kinematic_rows"`, `"kinematic_rhs"` (a null pointer, or a number
///   out of range), `"cone"` (the cone computation broke down);
/// - `"phases"` (`CROC_ERROR_BAD_COUNT`: none, or a null pointer;
///   `CROC_ERROR_CAPACITY`: more than `CROC_MAX_PHASES`, `index` the
///   count given);
/// - `"candidates"` (`index`: the count given, past
///   `CROC_MAX_CANDIDATES`);
/// - `croc_cone_*`: `"solver"`, `"row_count"`, `"rows"` (null, or
///   `CROC_ERROR_CAPACITY` with the rows of the cone as `index`);
/// - `"durations"` (`index`: the phase of the duration at fault),
///   `"sampling"`
///   (the formulation's parameter: `points_per_phase`, `time_step`,
///   `subdivisions`, `elevation` or `max_rounds`), `"max_rows"`
///   (`CROC_ERROR_OUT_OF_RANGE`: an adaptive budget below its first
///   round's rows, given as `index`);
/// - the variant's constraints (`CROC_ERROR_VARIANT_MISMATCH`): a
///   constraint name such as `"end_vel"`, or `"end_target"`,
///   `"end_velocity"`, `"robust_margin"`, `"max_angular_momentum"`,
///   `"max_angular_rate"` (a bound without angular momentum), or
///   `"angular_momentum"` (`index`: the variant) when a variant with
///   angular momentum meets a solver laid out by `croc_solver_init_*`, or
///   one without it a solver laid out by `croc_solver_init_angular_*`;
/// - the build's capacities (`CROC_ERROR_CAPACITY`): `"rows"` (`index`:
///   the rows the problem needs, past `CROC_MAX_ROWS`, or
///   `CROC_MAX_ANGULAR_ROWS` for a variant with angular momentum),
///   `"cone_rows"` (`index`: the rows of a phase's cone, past
///   `CROC_MAX_CONE_ROWS`), `"rays"` (`index`: `CROC_MAX_RAYS`, which
///   the double description ran past), `"phases"`;
/// - `"solver"`, `"problem"`, `"out"` (`CROC_ERROR_NULL_POINTER`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CrocErrorInfo {
    /// The code also returned.
    pub code: CrocError,
    /// Which one: a phase, a contact (`phase * 256 + contact`), an axis, a
    /// count or the rows needed, as `what` says; 0 when none applies.
    pub index: u32,
    /// The input at fault, NUL-terminated (empty when none applies).
    pub what: [c_char; 32],
}

pub(crate) fn info(code: CrocError, index: usize, what: &str) -> CrocErrorInfo {
    let mut name = Name::default();
    name.push(what.as_bytes());
    name.info(code, index)
}

/// A `CrocErrorInfo::what` written in parts (a contact's path is made of
/// five), each part one slice copy: a byte at a time through one iterator
/// chain with a bound test per byte cost a refused contact on the
/// Cortex-M4F more than its aim allows (`croc-ffi/qemu/budgets`).
#[derive(Default)]
pub(crate) struct Name {
    bytes: [u8; 32],
    len: usize,
}

impl Name {
    /// Appends `part`, cut short where it would reach the last byte, which
    /// stays 0: the name is NUL-terminated, possibly shortened.
    pub(crate) fn push(&mut self, part: &[u8]) {
        let room = self.bytes.get_mut(self.len..31).unwrap_or_default();
        let n = part.len().min(room.len());
        if let (Some(dst), Some(src)) = (room.get_mut(..n), part.get(..n)) {
            dst.copy_from_slice(src);
        }
        self.len += n;
    }

    /// The error report with this name.
    pub(crate) fn info(&self, code: CrocError, index: usize) -> CrocErrorInfo {
        CrocErrorInfo {
            code,
            index: u32::try_from(index).unwrap_or(u32::MAX),
            what: self.bytes.map(|b| b as c_char),
        }
    }
}

/// The C name of a kernel [`Field`] (a `CrocProblem*` or `CrocPhase`
/// field), and the index `CrocErrorInfo` gives with it: the phase of a
/// phase's rows, the phase of a duration, 0 otherwise.
pub(crate) fn c_field(field: Field) -> (&'static str, usize) {
    let name = match field {
        Field::Start(part) => return (state_name("start", part), 0),
        Field::Goal(part) => return (state_name("goal", part), 0),
        Field::Duration(i) => return ("durations", i),
        Field::ConeRows { phase, .. } => return ("cone_rows", phase),
        Field::ConeRhs(i) => return ("cone_rhs", i),
        Field::KinematicRows { phase, .. } => return ("kinematic_rows", phase),
        Field::KinematicRhs(i) => return ("kinematic_rhs", i),
        Field::Mass => "mass",
        Field::Gravity => "gravity",
        Field::Margin => "margin",
        Field::Tolerance => "tolerance",
        Field::Phases => "phases",
        Field::Durations => "durations",
        Field::Variant => "variant",
        Field::MaxVelocity => "max_velocity",
        Field::MaxAcceleration => "max_acceleration",
        Field::MaxAngularMomentum => "max_angular_momentum",
        Field::MaxAngularRate => "max_angular_rate",
        Field::Cost => "cost",
        Field::EndTarget => "end_target",
        Field::EndVelocity => "end_velocity",
        Field::FreePoint => "free_point",
        Field::AngularWeight => "angular_weight",
        Field::Region => "region",
        Field::RegionMin => "region_min",
        Field::RegionMax => "region_max",
        Field::Formulation => "sampling",
        Field::TimeStep => "time_step",
        Field::MaxRows => "max_rows",
        Field::Workspace => "rows",
    };
    (name, 0)
}

/// `CrocState`'s field `part` at `end` (`"start.dc"`).
fn state_name(end: &'static str, part: StatePart) -> &'static str {
    use StatePart as P;
    match (end, part) {
        ("start", P::Position) => "start.c",
        ("start", P::Velocity) => "start.dc",
        ("start", P::Acceleration) => "start.ddc",
        ("start", P::Jerk) => "start.dddc",
        ("start", P::AngularMomentum) => "start.l",
        (_, P::Position) => "goal.c",
        (_, P::Velocity) => "goal.dc",
        (_, P::Acceleration) => "goal.ddc",
        (_, P::Jerk) => "goal.dddc",
        (_, P::AngularMomentum) => "goal.l",
    }
}

/// The kernel's error as C reports it: its code, and the field in C's
/// names ([`c_field`]), with the index its code documents.
pub(crate) fn problem_error(e: &ProblemError) -> CrocErrorInfo {
    use CrocError as E;
    let (what, index) = c_field(e.field());
    match *e {
        ProblemError::NonFinite(_) => info(E::NonFinite, index, what),
        ProblemError::OutOfRange { .. }
        | ProblemError::NonPositive { .. }
        | ProblemError::BadSampling => info(E::OutOfRange, index, what),
        ProblemError::EmptyRegion(axis) => info(E::OutOfRange, axis, what),
        ProblemError::AdaptiveBudget { needed, .. } => info(E::OutOfRange, needed, what),
        ProblemError::NoPhase
        | ProblemError::DurationCount { .. }
        | ProblemError::NoDurations
        | ProblemError::RowLengthMismatch(_) => info(E::BadCount, index, what),
        ProblemError::TooManyPhases(n) => info(E::BadCount, n, what),
        ProblemError::PhaseCount { found, .. } => info(E::BadCount, found, what),
        // C names the constraint at fault, which `variant` only points to.
        ProblemError::VariantMismatch { constraint, .. } => {
            info(E::VariantMismatch, 0, constraint.name())
        }
        ProblemError::CostNeedsFreeEnd
        | ProblemError::CostNeedsFreeEndVelocity
        | ProblemError::BoundNeedsAngularMomentum(_) => info(E::VariantMismatch, index, what),
        ProblemError::Capacity { needed, .. } => info(E::Capacity, needed, what),
        // Not reached: the solve checks the layout against the variant first.
        ProblemError::Unknowns { variant, .. } => {
            info(E::VariantMismatch, variant, "angular_momentum")
        }
        ProblemError::MarginNeedsThreeUnknowns => info(E::VariantMismatch, 0, "robust_margin"),
        ProblemError::MarginWithoutContactRows => info(E::BadChoice, index, what),
        // `ProblemError` is `#[non_exhaustive]`: an error the kernel gains
        // before this table names it still reports its field, under the
        // code of a bad value, until it gets a line of its own above.
        _ => info(E::OutOfRange, index, what),
    }
}

/// The code of `result`, also written to `error` when it is not null.
///
/// # Safety
/// `error` is null or valid for one write.
pub(crate) unsafe fn report(
    result: Result<(), CrocErrorInfo>,
    error: *mut CrocErrorInfo,
) -> CrocError {
    let report = match result {
        Ok(()) => info(CrocError::Ok, 0, ""),
        Err(e) => e,
    };
    // SAFETY: `error` is null or misaligned (then nothing is written) or
    // valid for one write of a `CrocErrorInfo`: this function's contract,
    // which every entry point has from its C caller's (`error` null or valid).
    if let Some(slot) = unsafe { crate::pointer::write(error) } {
        *slot = report;
    }
    report.code
}
