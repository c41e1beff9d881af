//! The solver: laid out by C in memory it provides, holding the kernel's
//! workspaces and the contact cones.

use core::mem::{align_of, size_of, ManuallyDrop, MaybeUninit};

#[cfg(feature = "angular")]
use croc_kernel::problem::AngularWorkspace;
use croc_kernel::problem::Workspace;
use croc_kernel::Real;

use crate::contacts::Cones;
#[cfg(feature = "angular")]
use crate::limits::CROC_MAX_ANGULAR_ROWS;
#[cfg(feature = "f32")]
use crate::limits::CROC_SOLVER_BYTES_F32;
#[cfg(feature = "f64")]
use crate::limits::CROC_SOLVER_BYTES_F64;
use crate::limits::{CROC_MAX_ROWS, CROC_SOLVER_ALIGN};

/// A solver: the workspace of a problem and of its cones, in memory the
/// caller provides (opaque to C).
pub struct CrocSolver<F> {
    pub(crate) workspace: Rows<F>,
    pub(crate) cones: Cones<F>,
}

/// The problem's workspace, for three unknowns or for six (a variant with
/// angular momentum) in the same memory, as the solver was laid out
/// (`croc_solver_init_*` or `croc_solver_init_angular_*`).
///
/// A union with its own tag, chosen once when the memory is laid out: a
/// workspace built anywhere but straight into the caller's memory is built
/// on the stack first (tens of kilobytes, which firmware does not have).
pub(crate) struct Rows<F> {
    #[cfg(feature = "angular")]
    six: bool,
    storage: RowStorage<F>,
}

union RowStorage<F> {
    three: ManuallyDrop<Workspace<F, CROC_MAX_ROWS>>,
    #[cfg(feature = "angular")]
    six: ManuallyDrop<AngularWorkspace<F, CROC_MAX_ANGULAR_ROWS>>,
}

/// The workspace of one solve.
pub(crate) enum RowsOf<'w, F> {
    Three(&'w mut Workspace<F, CROC_MAX_ROWS>),
    #[cfg(feature = "angular")]
    Six(&'w mut AngularWorkspace<F, CROC_MAX_ANGULAR_ROWS>),
}

impl<F: Real> Rows<F> {
    const THREE: Self = Rows {
        #[cfg(feature = "angular")]
        six: false,
        storage: RowStorage {
            three: ManuallyDrop::new(Workspace::new()),
        },
    };
    /// The six-unknown workspace with its tag still `false`: zero bytes,
    /// as `THREE`, so either is written in place by one `memset` (a value
    /// with one byte set is built on the stack and copied: 154 KB in f32).
    /// [`CrocSolver::init`] sets the tag after.
    #[cfg(feature = "angular")]
    const SIX_UNTAGGED: Self = Rows {
        six: false,
        storage: RowStorage {
            six: ManuallyDrop::new(AngularWorkspace::new()),
        },
    };

    /// The workspace, as laid out.
    pub(crate) fn get(&mut self) -> RowsOf<'_, F> {
        // SAFETY: `six` names the field written when the memory was laid
        // out (`THREE` or `SIX`), the only write to the union.
        unsafe {
            #[cfg(feature = "angular")]
            if self.six {
                return RowsOf::Six(&mut self.storage.six);
            }
            RowsOf::Three(&mut self.storage.three)
        }
    }
}

impl<F> RowsOf<'_, F> {
    /// Whether it has six unknowns.
    pub(crate) fn six(&self) -> bool {
        match self {
            RowsOf::Three(_) => false,
            #[cfg(feature = "angular")]
            RowsOf::Six(_) => true,
        }
    }

    /// The rows it holds.
    pub(crate) fn capacity(&self) -> usize {
        match self {
            RowsOf::Three(_) => CROC_MAX_ROWS,
            #[cfg(feature = "angular")]
            RowsOf::Six(_) => CROC_MAX_ANGULAR_ROWS,
        }
    }
}

/// f32 solver (opaque).
pub type CrocSolverF32 = CrocSolver<f32>;

/// f64 solver (opaque).
pub type CrocSolverF64 = CrocSolver<f64>;

/// The sizes `build.rs` wrote to `croc_config.h` hold the solver on this
/// target: at least its bytes (measured on a 64-bit layout, which bounds a
/// 32-bit one), and at least its alignment. A build whose formula fell
/// behind the kernel's layout fails here, not in a C program.
const _: () = {
    #[cfg(feature = "f32")]
    assert!(
        size_of::<CrocSolverF32>() <= CROC_SOLVER_BYTES_F32,
        "CROC_SOLVER_BYTES_F32 (build.rs) is smaller than the f32 solver"
    );
    #[cfg(feature = "f64")]
    assert!(
        size_of::<CrocSolverF64>() <= CROC_SOLVER_BYTES_F64,
        "CROC_SOLVER_BYTES_F64 (build.rs) is smaller than the f64 solver"
    );
    assert!(
        align_of::<CrocSolverF32>() <= CROC_SOLVER_ALIGN
            && align_of::<CrocSolverF64>() <= CROC_SOLVER_ALIGN,
        "CROC_SOLVER_ALIGN (build.rs) is below a solver's alignment"
    );
};

impl<F: Real> CrocSolver<F> {
    /// Lays a solver out in `memory`, for six unknowns (angular momentum)
    /// or three; `None` when it is too small or misaligned.
    ///
    /// # Safety
    /// `memory` is null or valid for `bytes` writes, and not used otherwise
    /// while the solver lives.
    unsafe fn init<'m, const SIX: bool>(
        memory: *mut u8,
        bytes: usize,
        needed: usize,
    ) -> Option<&'m mut Self> {
        if memory.is_null() || bytes < needed || (memory as usize) % align_of::<Self>() != 0 {
            return None;
        }
        let slot = memory.cast::<MaybeUninit<Self>>();
        // SAFETY: `memory` is valid, large enough and aligned (checked),
        // and the caller gives it to the solver alone. The value is a
        // constant built by `const fn`s, written in place.
        unsafe {
            let slot = &mut *slot;
            let solver = slot.write(CrocSolver {
                #[cfg(feature = "angular")]
                workspace: if SIX { Rows::SIX_UNTAGGED } else { Rows::THREE },
                #[cfg(not(feature = "angular"))]
                workspace: Rows::THREE,
                cones: Cones::NEW,
            });
            // The union holds the field of six unknowns exactly when `SIX`.
            #[cfg(feature = "angular")]
            {
                solver.workspace.six = SIX;
            }
            Some(solver)
        }
    }
}

/// Bytes of memory an f32 solver needs: `CROC_SOLVER_BYTES_F32` of
/// `croc_config.h`, fixed by the build's capacities.
#[cfg(feature = "f32")]
#[no_mangle]
pub extern "C" fn croc_solver_bytes_f32() -> usize {
    CROC_SOLVER_BYTES_F32
}

/// Bytes of memory an f64 solver needs: `CROC_SOLVER_BYTES_F64`.
#[cfg(feature = "f64")]
#[no_mangle]
pub extern "C" fn croc_solver_bytes_f64() -> usize {
    CROC_SOLVER_BYTES_F64
}

/// The alignment a solver's memory needs (both float types):
/// `CROC_SOLVER_ALIGN`.
#[no_mangle]
pub extern "C" fn croc_solver_align() -> usize {
    CROC_SOLVER_ALIGN
}

/// Lays an f32 solver out in `memory` (`croc_solver_bytes_f32()` bytes,
/// aligned to `croc_solver_align()`) for the variants without angular
/// momentum; null when it is too small or misaligned. Laying the same
/// memory out again (with this or `croc_solver_init_angular_f32`) is how
/// a program switches.
///
/// # Safety
/// `memory` is null or valid for `bytes` writes, used by the solver alone.
#[cfg(feature = "f32")]
#[no_mangle]
pub unsafe extern "C" fn croc_solver_init_f32(memory: *mut u8, bytes: usize) -> *mut CrocSolverF32 {
    // SAFETY: `memory` is null or valid for `bytes` writes and given to the
    // solver alone (this function's contract), what `init` needs; `init` checks
    // null, size and alignment itself.
    unsafe { CrocSolver::init::<false>(memory, bytes, CROC_SOLVER_BYTES_F32) }
        .map_or(core::ptr::null_mut(), |s| s)
}

/// Lays an f64 solver out in `memory` (see `croc_solver_init_f32`).
///
/// # Safety
/// `memory` is null or valid for `bytes` writes, used by the solver alone.
#[cfg(feature = "f64")]
#[no_mangle]
pub unsafe extern "C" fn croc_solver_init_f64(memory: *mut u8, bytes: usize) -> *mut CrocSolverF64 {
    // SAFETY: as in `croc_solver_init_f32`: the contract gives what `init`
    // needs, which checks null, size and alignment itself.
    unsafe { CrocSolver::init::<false>(memory, bytes, CROC_SOLVER_BYTES_F64) }
        .map_or(core::ptr::null_mut(), |s| s)
}

/// Lays an f32 solver out in `memory` (the same bytes as
/// `croc_solver_init_f32`) for the variants with angular momentum: six
/// unknowns, at most `CROC_MAX_ANGULAR_ROWS` rows. The other variants
/// then fail with `CROC_ERROR_VARIANT_MISMATCH` (`"angular_momentum"`),
/// as these fail on a solver from `croc_solver_init_f32`.
///
/// # Safety
/// `memory` is null or valid for `bytes` writes, used by the solver alone.
#[cfg(all(feature = "f32", feature = "angular"))]
#[no_mangle]
pub unsafe extern "C" fn croc_solver_init_angular_f32(
    memory: *mut u8,
    bytes: usize,
) -> *mut CrocSolverF32 {
    // SAFETY: as in `croc_solver_init_f32`: the contract gives what `init`
    // needs, which checks null, size and alignment itself.
    unsafe { CrocSolver::init::<true>(memory, bytes, CROC_SOLVER_BYTES_F32) }
        .map_or(core::ptr::null_mut(), |s| s)
}

/// Lays an f64 solver out for angular momentum (see
/// `croc_solver_init_angular_f32`).
///
/// # Safety
/// `memory` is null or valid for `bytes` writes, used by the solver alone.
#[cfg(all(feature = "f64", feature = "angular"))]
#[no_mangle]
pub unsafe extern "C" fn croc_solver_init_angular_f64(
    memory: *mut u8,
    bytes: usize,
) -> *mut CrocSolverF64 {
    // SAFETY: as in `croc_solver_init_f32`: the contract gives what `init`
    // needs, which checks null, size and alignment itself.
    unsafe { CrocSolver::init::<true>(memory, bytes, CROC_SOLVER_BYTES_F64) }
        .map_or(core::ptr::null_mut(), |s| s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `build.rs` computes the sizes from the kernel's byte counts, apart
    /// from the layout; on the host they hold the solver (the compile-time
    /// check) and waste little of the caller's memory: under a kilobyte,
    /// one alignment per part and the padding the counts leave out.
    #[test]
    fn the_built_sizes_hold_the_solver_tightly() {
        #[cfg(feature = "f32")]
        {
            let slack = CROC_SOLVER_BYTES_F32 - size_of::<CrocSolverF32>();
            assert!(slack < 1024, "{slack} bytes more than the f32 solver");
        }
        #[cfg(feature = "f64")]
        {
            let slack = CROC_SOLVER_BYTES_F64 - size_of::<CrocSolverF64>();
            assert!(slack < 1024, "{slack} bytes more than the f64 solver");
        }
        assert!(CROC_SOLVER_ALIGN >= align_of::<CrocSolverF64>());
    }
}
