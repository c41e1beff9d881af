//! What a build of the C library holds, chosen when it is built:
//!
//! - **The curve variants.** By default every variant of the kernel
//!   (`croc_kernel::VariantId`); with `CROC_VARIANTS` set, only those
//!   named (canonical names, comma- or space-separated), expanded here by
//!   `curve_variants!` from the kernel's derivation output so that the
//!   library links their code alone; an unknown name fails the build with
//!   the macro's error, naming it. (The output is read from the checkout,
//!   `../croc-kernel/curves.json`: a selection needs the repository, the
//!   default build does not.)
//! - **The solver's capacities**, which fix its memory: `CROC_MAX_ROWS`,
//!   `CROC_MAX_ANGULAR_ROWS`, `CROC_MAX_PHASES`, `CROC_MAX_CONE_ROWS` and
//!   `CROC_MAX_RAYS` (see [`Capacities`]), e.g. for the walking step on a
//!   Cortex-M4F:
//!
//! ```text
//! CROC_VARIANTS=c0_dc0_dc1_c1 CROC_MAX_ROWS=512 CROC_MAX_PHASES=3 CROC_MAX_CONE_ROWS=64 \
//!     CROC_MAX_RAYS=128 cargo build --release --manifest-path croc-ffi/staticlib/Cargo.toml \
//!     --no-default-features --features f32,contacts
//! ```
//!
//! The capacities and the bytes a solver then needs go to the crate
//! (`$OUT_DIR/capacities.rs`) and to C: `croc_config.h`, which `croc.h`
//! includes, written to `$OUT_DIR` and next to the library
//! (`target/[<triple>/]<profile>/croc_config.h`), or into
//! `CROC_CONFIG_DIR` when that is set.

use std::fmt::Write as _;
use std::path::PathBuf;

use croc_kernel::cone::{cone_workspace_bytes, half_spaces_bytes, INCIDENCE_WORDS};
use croc_kernel::problem::{workspace_bytes, MAX_PHASES};
use croc_kernel::Real;

/// One capacity: its environment variable, default, accepted range, and
/// what it holds (the doc comment of its constant, in Rust and in C).
struct Capacity {
    name: &'static str,
    default: usize,
    min: usize,
    max: usize,
    doc: &'static str,
}

const ROWS: Capacity = Capacity {
    name: "CROC_MAX_ROWS",
    default: 2048,
    min: 6,
    max: 1 << 20,
    doc: "Rows a solver's workspace holds (the constraint rows of one problem; \
          `croc solve` prints a scenario's).",
};
const ANGULAR_ROWS: Capacity = Capacity {
    name: "CROC_MAX_ANGULAR_ROWS",
    default: 0,
    min: 6,
    max: 1 << 20,
    doc: "Rows it holds when laid out for a variant with angular momentum (six \
          unknowns; by default half of `CROC_MAX_ROWS`, which fit in the same bytes).",
};
const PHASES: Capacity = Capacity {
    name: "CROC_MAX_PHASES",
    default: MAX_PHASES,
    min: 1,
    max: MAX_PHASES,
    doc: "Phases of a problem (each phase given by contacts has a cone of its own \
          in the solver).",
};
const CONE_ROWS: Capacity = Capacity {
    name: "CROC_MAX_CONE_ROWS",
    default: 192,
    min: 6,
    max: 1 << 16,
    doc: "Rows of the wrench cone of one phase given by contacts.",
};
const RAYS: Capacity = Capacity {
    name: "CROC_MAX_RAYS",
    default: 768,
    min: 16,
    max: 1 << 16,
    doc: "Rays a cone computation holds at once: the current ones and, during an \
          insertion, the new ones (at most about 1.5 times the cone's rows on 400 \
          random stances).",
};

/// The capacities of this build.
struct Capacities {
    rows: usize,
    angular_rows: usize,
    phases: usize,
    cone_rows: usize,
    rays: usize,
    /// Words of the double description's incidence rows: the rays rounded
    /// up to a multiple of 64, from 2 words to the kernel's widest.
    incidence_words: usize,
}

/// The value of `option`'s variable, or its default; a build script
/// reports a bad value by failing, naming the variable and the range.
fn read(option: &Capacity) -> usize {
    println!("cargo::rerun-if-env-changed={}", option.name);
    let Ok(text) = std::env::var(option.name) else {
        return option.default;
    };
    match text.trim().parse::<usize>() {
        Ok(v) if (option.min..=option.max).contains(&v) => v,
        _ => panic!(
            "{}=`{text}`: expected a whole number from {} to {}",
            option.name, option.min, option.max
        ),
    }
}

impl Capacities {
    fn from_env() -> Self {
        let rows = read(&ROWS);
        let angular_rows = match read(&ANGULAR_ROWS) {
            0 => (rows / 2).max(6),
            n => n,
        };
        let rays = read(&RAYS);
        Capacities {
            rows,
            angular_rows,
            phases: read(&PHASES),
            cone_rows: read(&CONE_ROWS),
            rays,
            incidence_words: rays.div_ceil(64).clamp(2, INCIDENCE_WORDS),
        }
    }
}

/// What the build holds besides its capacities (croc-ffi's features).
struct Features {
    f32: bool,
    f64: bool,
    contacts: bool,
    angular: bool,
}

impl Features {
    fn from_env() -> Self {
        let on = |name: &str| std::env::var_os(format!("CARGO_FEATURE_{name}")).is_some();
        Features {
            f32: on("F32"),
            f64: on("F64"),
            contacts: on("CONTACTS"),
            angular: on("ANGULAR"),
        }
    }
}

/// The alignment C gives a solver's memory: the largest any part of it
/// needs on any target (`u128`'s on x86-64; `solver.rs` checks it).
const SOLVER_ALIGN: usize = 16;

/// Bytes an `F` solver needs (`CrocSolver<F>` in `src/solver.rs`): its
/// workspace (the larger of the two layouts) and, with contacts, its cone
/// storage. Measured on this machine's kernel, a 64-bit layout: every
/// part is at least as large there as on a 32-bit target, so this bounds
/// the solver everywhere; `solver.rs` checks it on the target, at compile
/// time. Each part is given its alignment once more, for the padding the
/// byte counts leave out.
fn solver_bytes<F: Real>(c: &Capacities, features: &Features) -> usize {
    let pad = SOLVER_ALIGN;
    let three = workspace_bytes::<F, 3>(c.rows) + pad;
    let six = if features.angular {
        workspace_bytes::<F, 6>(c.angular_rows) + pad
    } else {
        0
    };
    // The layout's tag.
    let workspace = three.max(six) + pad;
    let cones = if features.contacts {
        let rays = match c.incidence_words {
            2 => cone_workspace_bytes::<F, 2>(c.rays),
            3 => cone_workspace_bytes::<F, 3>(c.rays),
            4 => cone_workspace_bytes::<F, 4>(c.rays),
            5 => cone_workspace_bytes::<F, 5>(c.rays),
            6 => cone_workspace_bytes::<F, 6>(c.rays),
            7 => cone_workspace_bytes::<F, 7>(c.rays),
            _ => cone_workspace_bytes::<F, INCIDENCE_WORDS>(c.rays),
        };
        let one_cone = half_spaces_bytes::<F>(c.cone_rows) + pad;
        let zeros = c.cone_rows * size_of::<F>() + pad;
        rays + pad + c.phases * one_cone + zeros + pad
    } else {
        0
    };
    (workspace + cones).next_multiple_of(SOLVER_ALIGN)
}

fn variants() -> String {
    println!("cargo::rerun-if-env-changed=CROC_VARIANTS");
    let list = std::env::var("CROC_VARIANTS").unwrap_or_default();
    let names: Vec<&str> = list
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|name| !name.is_empty())
        .collect();
    for name in &names {
        if !name
            .bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
        {
            // A build script reports by failing: the message names the input.
            panic!("CROC_VARIANTS: `{name}` is not a variant name (such as c0_dc0_dc1_c1)");
        }
    }
    if names.is_empty() {
        "pub use croc_kernel::VariantId;\n".to_string()
    } else {
        format!(
            "croc_macros::curve_variants!(path = \"../croc-kernel/curves.json\", variants = [{}]);\n",
            names.join(", ")
        )
    }
}

/// The capacities and sizes as Rust constants (`src/limits.rs` includes
/// them) and as the C header `croc_config.h`.
fn constants(c: &Capacities, features: &Features) -> (String, String) {
    let mut rust = String::from("// Generated by croc-ffi/build.rs from the build's options.\n");
    let mut header = format!(
        "#ifndef CROC_CONFIG_H\n#define CROC_CONFIG_H\n\n\
         /* Generated by croc-ffi/build.rs for this build of libcroc.a (version {}):\n \
         * its capacities, chosen by the variables of the same names when it was\n \
         * built, and the memory a solver needs. Do not edit: build again. */\n\n",
        env!("CARGO_PKG_VERSION")
    );
    let version = |part: &str| std::env::var(part).unwrap_or_default();
    let _ = writeln!(
        header,
        "/* The library's version, as croc_version() returns it. */\n\
         #define CROC_VERSION \"{}\"\n#define CROC_VERSION_MAJOR {}\n\
         #define CROC_VERSION_MINOR {}\n#define CROC_VERSION_PATCH {}\n",
        version("CARGO_PKG_VERSION"),
        version("CARGO_PKG_VERSION_MAJOR"),
        version("CARGO_PKG_VERSION_MINOR"),
        version("CARGO_PKG_VERSION_PATCH"),
    );
    let mut both = |name: &str, value: usize, doc: &str| {
        let _ = writeln!(rust, "/// {doc}\npub const {name}: usize = {value};");
        let _ = writeln!(header, "/* {doc} */\n#define {name} {value}\n");
    };
    both(ROWS.name, c.rows, ROWS.doc);
    both(ANGULAR_ROWS.name, c.angular_rows, ANGULAR_ROWS.doc);
    both(PHASES.name, c.phases, PHASES.doc);
    both(CONE_ROWS.name, c.cone_rows, CONE_ROWS.doc);
    both(RAYS.name, c.rays, RAYS.doc);
    let align_doc = "The alignment a solver's memory needs (both float types).";
    both("CROC_SOLVER_ALIGN", SOLVER_ALIGN, align_doc);
    if features.f32 {
        let doc = "Bytes of memory an f32 solver needs, `croc_solver_bytes_f32()`: \
                   `static uint8_t memory[CROC_SOLVER_BYTES_F32]`, aligned to \
                   `CROC_SOLVER_ALIGN`.";
        both(
            "CROC_SOLVER_BYTES_F32",
            solver_bytes::<f32>(c, features),
            doc,
        );
    }
    if features.f64 {
        let doc = "Bytes of memory an f64 solver needs, `croc_solver_bytes_f64()`.";
        both(
            "CROC_SOLVER_BYTES_F64",
            solver_bytes::<f64>(c, features),
            doc,
        );
    }
    let _ = writeln!(
        rust,
        "/// Words of the double description's incidence rows (from `CROC_MAX_RAYS`).\n\
         #[allow(dead_code)] // read by the `contacts` build only\n\
         pub(crate) const INCIDENCE_WORDS: usize = {};",
        c.incidence_words
    );
    for (name, on) in [
        ("F32", features.f32),
        ("F64", features.f64),
        ("CONTACTS", features.contacts),
        ("ANGULAR", features.angular),
    ] {
        let _ = writeln!(
            header,
            "/* Whether the library was built with the `{}` feature. */\n#define CROC_HAS_{name} {}\n",
            name.to_lowercase(),
            u8::from(on)
        );
    }
    header.push_str("#endif /* CROC_CONFIG_H */\n");
    (rust, header)
}

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    std::fs::write(out.join("variants.rs"), variants()).expect("OUT_DIR is writable");
    let capacities = Capacities::from_env();
    let features = Features::from_env();
    let (rust, header) = constants(&capacities, &features);
    std::fs::write(out.join("capacities.rs"), rust).expect("OUT_DIR is writable");
    std::fs::write(out.join("croc_config.h"), &header).expect("OUT_DIR is writable");
    // Next to the library: OUT_DIR is <target>/[<triple>/]<profile>/build/<crate>-<hash>/out.
    println!("cargo::rerun-if-env-changed=CROC_CONFIG_DIR");
    let beside = match std::env::var_os("CROC_CONFIG_DIR") {
        Some(dir) => Some(PathBuf::from(dir)),
        None => out.ancestors().nth(3).map(PathBuf::from),
    };
    if let Some(dir) = beside {
        let _ = std::fs::create_dir_all(&dir);
        if let Err(e) = std::fs::write(dir.join("croc_config.h"), &header) {
            println!(
                "cargo::warning=croc_config.h not written to {}: {e}",
                dir.display()
            );
        }
    }
}
