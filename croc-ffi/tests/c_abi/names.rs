//! The C ABI's words and numbers: status names as the kernel (and so the
//! command) spells them, error names as the header spells the codes,
//! variant names with `snprintf`'s length rule, the version.

use std::ffi::CStr;

use croc_ffi::{
    croc_error_name, croc_status_name, croc_variant_count, croc_variant_name, croc_version,
    status_code,
};
use croc_kernel::problem::Status;
use croc_kernel::VariantId;

fn text(p: *const std::ffi::c_char) -> String {
    // SAFETY: the functions return static NUL-terminated strings.
    unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string()
}

#[test]
fn every_status_has_the_kernels_name_and_its_own_number() {
    let all = [
        Status::Feasible,
        Status::Infeasible,
        Status::IterationLimit,
        Status::NumericalError,
        Status::Undecided,
    ];
    let mut numbers: Vec<u32> = all.iter().map(|s| status_code(*s)).collect();
    for s in all {
        assert_eq!(text(croc_status_name(status_code(s))), s.name());
    }
    numbers.sort_unstable();
    numbers.dedup();
    assert_eq!(numbers, [0, 1, 2, 3, 4]);
    assert_eq!(text(croc_status_name(5)), "unknown");
    assert_eq!(text(croc_status_name(u32::MAX)), "unknown");
}

/// Read from the committed header, not from the Rust enum: each
/// `CROC_ERROR_<NAME> = <n>` line gives code `n` the name `<name>`.
#[test]
fn every_error_code_has_the_name_of_its_constant() {
    let header = include_str!("../../include/croc.h");
    let mut seen = 0;
    for line in header.lines() {
        let Some(rest) = line.trim().strip_prefix("CROC_ERROR_") else {
            continue;
        };
        let (name, number) = rest.trim_end_matches(',').split_once(" = ").unwrap();
        let code: u32 = number.parse().unwrap();
        assert_eq!(text(croc_error_name(code)), name.to_lowercase(), "{line}");
        seen += 1;
    }
    assert_eq!(seen, croc_ffi::CrocError::ALL.len());
    assert_eq!(text(croc_error_name(seen as u32)), "unknown");
    assert_eq!(text(croc_error_name(u32::MAX)), "unknown");
}

#[test]
fn a_variant_name_says_the_length_it_needs() {
    let name = VariantId::ALL[0].name();
    // SAFETY: a null buffer of capacity 0, and buffers of their length.
    unsafe {
        assert_eq!(croc_variant_name(0, std::ptr::null_mut(), 0), name.len());
        let mut short = vec![0x55 as std::ffi::c_char; name.len()];
        assert_eq!(
            croc_variant_name(0, short.as_mut_ptr(), short.len()),
            name.len()
        );
        assert!(
            short.iter().all(|c| *c == 0x55),
            "a short buffer is left alone"
        );
        let mut fits = vec![0 as std::ffi::c_char; name.len() + 1];
        assert_eq!(
            croc_variant_name(0, fits.as_mut_ptr(), fits.len()),
            name.len()
        );
        assert_eq!(text(fits.as_ptr()), name);
        assert_eq!(
            croc_variant_name(croc_variant_count(), fits.as_mut_ptr(), fits.len()),
            0
        );
    }
}

#[test]
fn the_version_is_the_crates() {
    assert_eq!(text(croc_version()), env!("CARGO_PKG_VERSION"));
}

/// Every name the library writes to `CrocErrorInfo::what` is one the
/// header lists, and every name the header lists is one it writes: the
/// names are read from the source (the literal of every `info(...)` and
/// `choice(...)` call, and of the field and state names `error.rs` maps
/// the kernel's errors to) and from the header's list (every quoted word
/// of `CrocErrorInfo`'s comment). The constraint names and the contact
/// paths are the two families the list gives by example and by pattern.
#[test]
fn every_error_name_the_library_writes_is_the_headers_and_back() {
    use std::collections::BTreeSet;
    let quoted = |text: &str| -> Vec<String> {
        let mut out = Vec::new();
        let mut rest = text;
        while let Some(start) = rest.find('"') {
            let Some(len) = rest[start + 1..].find('"') else {
                break;
            };
            out.push(rest[start + 1..start + 1 + len].to_string());
            rest = &rest[start + len + 2..];
        }
        out
    };
    // The library's side.
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut written = BTreeSet::new();
    for entry in std::fs::read_dir(&src).unwrap() {
        let text = std::fs::read_to_string(entry.unwrap().path()).unwrap();
        for call in ["info(", "choice("] {
            for (at, _) in text.match_indices(call) {
                // The call's text up to its closing parenthesis.
                let args = &text[at + call.len()..];
                let args = &args[..args.find(')').unwrap_or(args.len())];
                if let Some(name) = quoted(args).last() {
                    written.insert(name.clone());
                }
            }
        }
    }
    let error_rs = std::fs::read_to_string(src.join("error.rs")).unwrap();
    let maps =
        &error_rs[error_rs.find("fn c_field").unwrap()..error_rs.find("fn problem_error").unwrap()];
    for name in quoted(maps) {
        // `state_name`'s arguments ("start", "goal") are not names.
        if name != "start" && name != "goal" {
            written.insert(name);
        }
    }
    written.remove("");
    // The header's side: the quoted words of CrocErrorInfo's comment.
    let header = include_str!("../../include/croc.h");
    let comment_end = header
        .find("typedef struct {\n")
        .and_then(|_| header.find("} CrocErrorInfo;"))
        .unwrap();
    let comment_start = header[..comment_end]
        .rfind("// Which input an error is about.")
        .unwrap();
    let listed: BTreeSet<String> = quoted(&header[comment_start..comment_end])
        .into_iter()
        .filter(|n| !n.starts_with("phases[p]"))
        .collect();
    let constraints: BTreeSet<String> = croc_kernel::Constraint::ALL
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let unlisted: Vec<_> = written
        .iter()
        .filter(|n| !listed.contains(*n) && !constraints.contains(*n))
        .collect();
    assert!(
        unlisted.is_empty(),
        "written but not in croc.h's list: {unlisted:?}"
    );
    let unwritten: Vec<_> = listed
        .iter()
        .filter(|n| !written.contains(*n) && !constraints.contains(*n))
        .collect();
    assert!(
        unwritten.is_empty(),
        "in croc.h's list but never written: {unwritten:?}"
    );
    assert!(written.len() > 50, "{written:?}");
}
