//! `libcroc.a`: the C ABI of `croc-ffi` (header `croc-ffi/include/croc.h`)
//! as a `#![no_std]` static library.
//!
//! - **no_std, no alloc:** no global allocator is defined, so any use of
//!   `alloc` by the kernel fails to link.
//! - **No panic:** the panic handler calls `croc_kernel_panic_is_reachable`,
//!   which is defined nowhere. Built with fat LTO, only code reachable from
//!   the exported functions survives, so a C program links against this
//!   library exactly when no exported function keeps a panic path after
//!   optimisation; `.ci/run` also checks the archive with `nm`.
//! - With the `harness` feature, [`harness`] adds entry points that cover
//!   the rest of the kernel's API (every variant, the cone steps, the QP,
//!   the cone cache and the duration searches) for `c/harness.c`.

#![no_std]

// Linked for its `#[no_mangle]` functions, the library's whole interface.
pub use croc_ffi;

#[cfg(feature = "harness")]
pub mod harness;

extern "C" {
    /// Defined nowhere: referenced only if a panic path survives.
    fn croc_kernel_panic_is_reachable() -> !;
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    // SAFETY: never called; a reference to it makes the link fail.
    unsafe { croc_kernel_panic_is_reachable() }
}

/// The precompiled `core` of a std target references the unwinding
/// personality even with `panic = "abort"`; nothing calls it here.
#[no_mangle]
pub extern "C" fn rust_eh_personality() {}
