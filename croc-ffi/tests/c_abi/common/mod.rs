//! What the C ABI tests share: a flat foot, heap memory for an f64 solver,
//! variant ids, and compiling a C program against `libcroc.a`.
#![allow(dead_code)] // each test binary uses part of it

use std::alloc::{alloc_zeroed, dealloc, Layout};
use std::path::Path;
use std::process::Command;

use croc_ffi::*;

/// A flat rectangular foot at the origin, as the shipped scenarios'.
pub const FOOT: CrocContactF64 = CrocContact {
    kind: CROC_CONTACT_RECTANGLE,
    position: [0.0; 3],
    normal: [0.0, 0.0, 1.0],
    rotation: [[0.0; 3]; 3],
    length: 0.2172,
    width: 0.138,
    mu: 0.5,
};

/// Solver memory from the heap, freed on drop.
pub struct Memory {
    ptr: *mut u8,
    layout: Layout,
    /// The solver laid out in it.
    pub solver: *mut CrocSolverF64,
}

impl Memory {
    /// A solver for six unknowns (`angular`) or three.
    pub fn new(angular: bool) -> Memory {
        let layout = Layout::from_size_align(croc_solver_bytes_f64(), croc_solver_align()).unwrap();
        // SAFETY: a non-zero layout; freed in `drop`.
        let ptr = unsafe { alloc_zeroed(layout) };
        let mut memory = Memory {
            ptr,
            layout,
            solver: std::ptr::null_mut(),
        };
        memory.lay_out(angular);
        memory
    }

    /// Lays the memory out again, for six unknowns or three.
    pub fn lay_out(&mut self, angular: bool) {
        let init = if angular {
            croc_solver_init_angular_f64
        } else {
            croc_solver_init_f64
        };
        // SAFETY: `ptr` holds the solver's bytes, aligned.
        self.solver = unsafe { init(self.ptr, self.layout.size()) };
        assert!(!self.solver.is_null());
    }

    /// `p` on one foot for `duration`: the answer, or the error's `what`
    /// and `index`.
    pub fn solve(
        &mut self,
        p: &CrocProblemF64,
        duration: f64,
    ) -> Result<CrocSolutionF64, (String, u32)> {
        self.solve_on(p, &FOOT, duration)
    }

    /// `p` as given (its phases) at one duration per phase.
    pub fn solve_phases(
        &mut self,
        p: &CrocProblemF64,
        durations: &[f64],
    ) -> Result<CrocSolutionF64, (String, u32)> {
        assert_eq!(durations.len(), p.phase_count);
        let mut out = std::mem::MaybeUninit::<CrocSolutionF64>::uninit();
        let mut error = std::mem::MaybeUninit::<CrocErrorInfo>::uninit();
        // SAFETY: every pointer is valid for what it describes.
        let code = unsafe {
            croc_solve_f64(
                self.solver,
                p,
                durations.as_ptr(),
                out.as_mut_ptr(),
                error.as_mut_ptr(),
            )
        };
        // SAFETY: the call fills the error in; the answer on success.
        unsafe { answer(code, out, error) }
    }

    /// `croc_solve_best_f64` (`best`) or `croc_solve_first_feasible_f64`
    /// over one-phase candidates: the answer and the winner.
    pub fn search(
        &mut self,
        p: &CrocProblemF64,
        candidates: &[f64],
        best: bool,
    ) -> Result<(CrocSolutionF64, i32), (String, u32)> {
        let search = if best {
            croc_solve_best_f64
        } else {
            croc_solve_first_feasible_f64
        };
        let mut out = std::mem::MaybeUninit::<CrocSolutionF64>::uninit();
        let mut error = std::mem::MaybeUninit::<CrocErrorInfo>::uninit();
        let mut winner = -2;
        // SAFETY: every pointer is valid for what it describes.
        let code = unsafe {
            search(
                self.solver,
                p,
                candidates.as_ptr(),
                candidates.len() / p.phase_count.max(1),
                out.as_mut_ptr(),
                &mut winner,
                error.as_mut_ptr(),
            )
        };
        // SAFETY: as above.
        unsafe { answer(code, out, error) }.map(|s| (s, winner))
    }

    /// `p` on the contact `foot` for `duration`.
    pub fn solve_on(
        &mut self,
        p: &CrocProblemF64,
        foot: &CrocContactF64,
        duration: f64,
    ) -> Result<CrocSolutionF64, (String, u32)> {
        let phase = contact_phase(foot, 1);
        let p = CrocProblem {
            phases: &phase,
            phase_count: 1,
            ..*p
        };
        self.solve_phases(&p, &[duration])
    }
}

/// The answer of a call that returned `code`, or its error's `what` and
/// `index`.
///
/// # Safety
/// The call wrote `error`, and `out` when `code` is `CROC_ERROR_OK`.
unsafe fn answer(
    code: CrocError,
    out: std::mem::MaybeUninit<CrocSolutionF64>,
    error: std::mem::MaybeUninit<CrocErrorInfo>,
) -> Result<CrocSolutionF64, (String, u32)> {
    // SAFETY: as documented.
    let error = unsafe { error.assume_init() };
    if code != CrocError::Ok {
        // SAFETY: `what` is NUL-terminated.
        let what = unsafe { std::ffi::CStr::from_ptr(error.what.as_ptr()) };
        return Err((what.to_str().unwrap().to_string(), error.index));
    }
    // SAFETY: as documented.
    Ok(unsafe { out.assume_init() })
}

impl Drop for Memory {
    fn drop(&mut self) {
        // SAFETY: allocated in `new` with this layout.
        unsafe { dealloc(self.ptr, self.layout) };
    }
}

/// The zero-step of a 50 kg robot at 0.8 m over the origin, pushed at
/// `speed` m/s along x, over `variant` with `cost` (no phases yet).
pub fn zero_step(variant_name: &std::ffi::CStr, speed: f64, cost: u32) -> CrocProblemF64 {
    CrocProblemF64 {
        mass: 50.0,
        gravity: [0.0, 0.0, -9.81],
        kind: CROC_KIND_ZERO_STEP,
        variant: variant(variant_name),
        start: CrocState {
            c: [0.0, 0.0, 0.8],
            dc: [speed, 0.0, 0.0],
            ..Default::default()
        },
        cost,
        ..Default::default()
    }
}

/// A phase standing on the `count` contacts at `contacts`.
pub fn contact_phase(contacts: *const CrocContactF64, count: usize) -> CrocPhaseF64 {
    CrocPhase {
        support: CROC_SUPPORT_CONTACTS,
        contacts,
        contact_count: count,
        cone_rows: std::ptr::null(),
        cone_rhs: std::ptr::null(),
        cone_count: 0,
        kinematic_rows: std::ptr::null(),
        kinematic_rhs: std::ptr::null(),
        kinematic_count: 0,
    }
}

/// The id of the variant `name`.
pub fn variant(name: &std::ffi::CStr) -> u32 {
    // SAFETY: a NUL-terminated name.
    u32::try_from(unsafe { croc_variant_by_name(name.as_ptr()) }).unwrap()
}

/// `name` in this build's target directory, wherever `CARGO_TARGET_DIR`
/// puts it (`CARGO_TARGET_TMPDIR` is `<target>/tmp`).
pub fn in_target_dir(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .unwrap_or(Path::new("target"))
        .join(name)
}

/// Compiles the C program `source` against `lib` into `exe` (C11, every
/// warning an error), with the repository's `croc.h` and the build's
/// `croc_config.h` (beside `lib`).
pub fn compile_c(source: &Path, lib: &Path, exe: &Path) {
    let include = Path::new(env!("CARGO_MANIFEST_DIR")).join("include");
    let config = lib.parent().expect("the library is in a directory");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let out = Command::new(cc)
        .args(["-std=c11", "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(include)
        .arg("-I")
        .arg(config)
        .arg(source)
        .arg(lib)
        .args(["-lm", "-o"])
        .arg(exe)
        .output()
        .expect("a C compiler runs");
    assert!(
        out.status.success(),
        "compiling {} failed:\n{}",
        source.display(),
        String::from_utf8_lossy(&out.stderr)
    );
}
