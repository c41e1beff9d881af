//! The committed C header is what cbindgen generates from the source now.
//! `CROC_UPDATE_HEADER=1 cargo test -p croc-ffi --test c_abi header` rewrites it.

use std::path::PathBuf;

#[test]
fn the_committed_header_is_up_to_date() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut generated = Vec::new();
    cbindgen::generate(&dir)
        .expect("cbindgen reads croc-ffi")
        .write(&mut generated);
    let generated = String::from_utf8(generated).unwrap();
    let path = dir.join("include/croc.h");
    if std::env::var_os("CROC_UPDATE_HEADER").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != generated {
        let diff = similar::TextDiff::from_lines(committed.as_str(), generated.as_str())
            .unified_diff()
            .header("committed", "generated")
            .to_string();
        panic!(
            "{} is stale (CROC_UPDATE_HEADER=1 cargo test -p croc-ffi --test c_abi header rewrites it):\n{diff}",
            path.display()
        );
    }
}

/// The worst cases the header's and croc-ffi/README.md's docs state are the
/// constants of croc-ffi/qemu/bounds (which the on-target run checks and
/// `bash croc-ffi/qemu/run.sh --fit` writes): after a fit, the docs are
/// rewritten from the message of this test.
#[test]
fn the_documented_worst_cases_are_the_measured_bounds() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let bounds = std::fs::read_to_string(dir.join("qemu/bounds")).unwrap();
    // One line per machine and bound: `m4 cone base=... stack=...`.
    let mut expected = Vec::new();
    for line in bounds
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let words: Vec<&str> = line.split_whitespace().collect();
        let machine = match words[0] {
            "m4" => "M4F (f32)",
            "m7" => "M7 (f64)",
            other => panic!("qemu/bounds: unknown machine {other}"),
        };
        let field = |name: &str| {
            words[2..]
                .iter()
                .find_map(|w| w.strip_prefix(name).and_then(|v| v.strip_prefix('=')))
                .unwrap_or_else(|| panic!("qemu/bounds: {line}: no {name}"))
        };
        // The terms in the docs' words, those of coefficient 0 left out.
        let terms: &[(&str, &str)] = match words[1] {
            "cone" => &[
                ("base", ""),
                ("points", " P"),
                ("generator_rays", " G rho"),
                ("generator_rays2", " G rho^2"),
            ],
            "solve" => &[
                ("base", ""),
                ("rows", " n"),
                ("row_iterations", " n k"),
                ("iterations", " k"),
                ("phases", " m"),
            ],
            "contacts" => &[("base", "")],
            "best" => &[("base", "")],
            other => panic!("qemu/bounds: unknown bound {other}"),
        };
        let mut sum: Vec<String> = match words[1] {
            "contacts" => vec!["cones".into(), "solve".into()],
            "best" => vec!["cones".into(), "solves".into(), "largest solve".into()],
            _ => Vec::new(),
        };
        for (name, unit) in terms {
            let c = field(name);
            if c != "0" {
                sum.push(format!("{c}{unit}"));
            }
        }
        expected.push(format!(
            "{machine}: {} instructions, stack {} B",
            sum.join(" + "),
            field("stack")
        ));
    }
    assert_eq!(expected.len(), 8, "two machines, four bounds each");
    // The docs' words with the comment marks and line breaks gone.
    let flat = |text: &str| {
        text.lines()
            .map(|l| {
                l.trim()
                    .trim_start_matches("//")
                    .trim_start_matches('-')
                    .trim()
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    for file in ["include/croc.h", "README.md"] {
        let text = flat(&std::fs::read_to_string(dir.join(file)).unwrap());
        let missing: Vec<&String> = expected
            .iter()
            .filter(|e| !text.contains(e.as_str()))
            .collect();
        assert!(
            missing.is_empty(),
            "croc-ffi/{file} does not state these bounds of croc-ffi/qemu/bounds:\n{}",
            missing
                .iter()
                .map(|m| format!("  {m}"))
                .collect::<Vec<_>>()
                .join("\n")
        );
    }
}
