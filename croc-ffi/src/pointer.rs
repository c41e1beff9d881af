//! C's pointers read as Rust slices, with the checks every entry point
//! makes (null, alignment) in one place.

/// A slice from a C pointer and count: empty for count 0 (any pointer),
/// `None` for a null pointer with a positive count.
///
/// # Safety
/// A non-null `ptr` points to `count` valid, aligned values that outlive `'a`.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, count: usize) -> Option<&'a [T]> {
    if count == 0 {
        Some(&[])
    } else if ptr.is_null() || (ptr as usize) % align_of::<T>() != 0 {
        None
    } else {
        // SAFETY: `ptr` is non-null and aligned (checked just above) and `count
        // > 0`; the caller's contract (`# Safety`) makes it point to `count`
        // valid values that outlive `'a`.
        Some(unsafe { core::slice::from_raw_parts(ptr, count) })
    }
}
