//! C's pointers read as Rust references and slices, with the checks every
//! entry point makes (null, alignment) in one place: a misaligned pointer
//! from C is refused like a null one, never dereferenced.

/// Whether `ptr` is non-null and aligned for `T`.
pub(crate) fn usable<T>(ptr: *const T) -> bool {
    !ptr.is_null() && (ptr as usize) % align_of::<T>() == 0
}

/// One struct from a C pointer, for reads: `None` for a null or misaligned
/// pointer.
///
/// # Safety
/// A non-null, aligned `ptr` points to a valid `T` that nothing writes to
/// during `'a`.
pub(crate) unsafe fn read<'a, T>(ptr: *const T) -> Option<&'a T> {
    if usable(ptr) {
        // SAFETY: non-null and aligned (checked just above); valid and not
        // written to during `'a` by the caller's contract (`# Safety`).
        Some(unsafe { &*ptr })
    } else {
        None
    }
}

/// One struct from a C pointer, for writes: `None` for a null or misaligned
/// pointer.
///
/// # Safety
/// A non-null, aligned `ptr` points to a `T` valid for reads and writes
/// that nothing else reads or writes during `'a`.
pub(crate) unsafe fn write<'a, T>(ptr: *mut T) -> Option<&'a mut T> {
    if usable(ptr.cast_const()) {
        // SAFETY: non-null and aligned (checked just above); valid and
        // referenced by nothing else during `'a` by the caller's contract.
        Some(unsafe { &mut *ptr })
    } else {
        None
    }
}

/// A slice from a C pointer and count: empty for count 0 (any pointer),
/// `None` for a null pointer with a positive count.
///
/// # Safety
/// A non-null `ptr` points to `count` valid, aligned values that outlive `'a`.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, count: usize) -> Option<&'a [T]> {
    if count == 0 {
        Some(&[])
    } else if !usable(ptr) {
        None
    } else {
        // SAFETY: `ptr` is non-null and aligned (checked just above) and `count
        // > 0`; the caller's contract (`# Safety`) makes it point to `count`
        // valid values that outlive `'a`.
        Some(unsafe { core::slice::from_raw_parts(ptr, count) })
    }
}
