//! The curve variants the C library offers. By default every variant of
//! the kernel (`croc_kernel::VariantId`); with `CROC_VARIANTS` set at build
//! time, only those named, e.g.
//!
//! ```text
//! CROC_VARIANTS=c0_dc0_dc1_c1,c0_dc0_dc1_ddc1 cargo build --release \
//!     --manifest-path croc-ffi/staticlib/Cargo.toml
//! ```
//!
//! Names are the canonical ones (`croc_variant_name` prints them), comma-
//! or space-separated. They are expanded here by `curve_variants!` from the
//! kernel's derivation output, so the library links their code alone; an
//! unknown name fails the build with the macro's error, naming it.
//! (The output is read from the checkout, `../croc-kernel/curves.json`: a
//! selection needs the repository, the default build does not.)

use std::path::PathBuf;

fn main() {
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
    let code = if names.is_empty() {
        "pub use croc_kernel::VariantId;\n".to_string()
    } else {
        format!(
            "croc_macros::curve_variants!(path = \"../croc-kernel/curves.json\", variants = [{}]);\n",
            names.join(", ")
        )
    };
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    std::fs::write(out.join("variants.rs"), code).expect("OUT_DIR is writable");
}
