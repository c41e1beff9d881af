//! What this build offers: its variants (by name and id), its defaults and
//! its version.

use core::ffi::c_char;

use croc_kernel::problem::Settings;
use croc_kernel::ConstraintSet;

use crate::built::VariantId;

/// How many curve variants there are (ids `0..count`).
#[no_mangle]
pub extern "C" fn croc_variant_count() -> u32 {
    u32::try_from(VariantId::ALL.len()).unwrap_or(0)
}

/// The id of the variant named `name` (NUL-terminated, e.g.
/// `"c0_dc0_dc1_c1"`, parts in any order), or -1.
///
/// # Safety
/// `name` is null or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn croc_variant_by_name(name: *const c_char) -> i32 {
    if name.is_null() {
        return -1;
    }
    // SAFETY: `name` is non-null (checked) and, by the contract, a
    // NUL-terminated string, which `CStr::from_ptr` reads up to its NUL; the
    // `CStr` lives only during this call.
    let name = unsafe { core::ffi::CStr::from_ptr(name) };
    let Ok(name) = name.to_str() else { return -1 };
    ConstraintSet::from_variant_name(name)
        .and_then(|set| {
            VariantId::ALL
                .iter()
                .position(|v| v.info().constraints == set)
        })
        .and_then(|i| i32::try_from(i).ok())
        .unwrap_or(-1)
}

/// Copies the canonical name of variant `id` into `buffer` (`capacity`
/// bytes, NUL-terminated) and returns the name's length without the NUL,
/// as `snprintf` does: a result `>= capacity` means nothing was written,
/// and a buffer of the result plus one bytes holds it (a null `buffer`
/// with `capacity` 0 asks for the length alone). 0 for an unknown id.
///
/// # Safety
/// `buffer` is null or valid for `capacity` writes.
#[no_mangle]
pub unsafe extern "C" fn croc_variant_name(id: u32, buffer: *mut c_char, capacity: usize) -> usize {
    let Some(v) = usize::try_from(id).ok().and_then(|i| VariantId::ALL.get(i)) else {
        return 0;
    };
    let name = v.info().name.as_bytes();
    if buffer.is_null() || capacity <= name.len() {
        return name.len();
    }
    // SAFETY: `buffer` is valid for `capacity > name.len()` writes.
    let out = unsafe { core::slice::from_raw_parts_mut(buffer, capacity) };
    for (dst, src) in out.iter_mut().zip(name.iter().chain([&0u8])) {
        *dst = *src as c_char;
    }
    name.len()
}

/// The default iteration budget per QP.
#[no_mangle]
pub extern "C" fn croc_default_max_iterations() -> u32 {
    u32::try_from(Settings::<f64>::new().max_iterations).unwrap_or(u32::MAX)
}

/// This library's version (`"0.1.0"`), NUL-terminated and static: the
/// croc-ffi crate's, which moves with the kernel's.
#[no_mangle]
pub extern "C" fn croc_version() -> *const c_char {
    const VERSION: &core::ffi::CStr = match core::ffi::CStr::from_bytes_with_nul(
        concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes(),
    ) {
        Ok(v) => v,
        Err(_) => c"unknown",
    };
    VERSION.as_ptr()
}
