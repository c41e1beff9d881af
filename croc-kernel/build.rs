//! Which square root the kernel may take from a 32-bit Arm FPU, told to
//! the code as a cfg that any compiler sets alike, stable or not.
//!
//! The FPU's features (`fpregs`, `vfp2`, `fp64`) are unstable cfgs: a
//! stable rustc does not show them (`rustc --print cfg --target
//! thumbv7em-none-eabihf` lists no `target_feature`), so code keyed on
//! them takes libm's software square root on a stable build and the FPU's
//! on a nightly one. Single precision needs no cfg: every hard-float Arm
//! target (`target_abi = "eabihf"`) has an FPU with `vsqrt.f32`. Double
//! precision does, and only some: this script sets `croc_arm_fpu_f64`
//! where the FPU has it, from what cargo tells every build script:
//!
//! - the target features when they are shown (`fp64`: a nightly, or
//!   `RUSTC_BOOTSTRAP=1` as Debian's toolchain route uses);
//! - otherwise the flags: `-C target-cpu` naming a core whose FPU has
//!   double precision (Cortex-M7, M55, M85, every Cortex-A and Cortex-R
//!   with an FPU), or `-C target-feature=+fp64` (or `+fp-armv8d16`,
//!   `+vfp3`, `+vfp4`, `+fp-armv8`), unless `-fp64` takes it away (a
//!   Cortex-M7 with the single-precision FPU);
//! - an A- or R-profile hard-float target (`armv7-unknown-linux-gnueabihf`
//!   and the like), whose baseline FPU (VFPv3-D16) has double precision.

use std::env;

/// Cores whose FPU (as LLVM models each `target-cpu`) has double precision.
const DOUBLE_PRECISION_CORES: [&str; 3] = ["cortex-m7", "cortex-m55", "cortex-m85"];

/// `-C target-feature` entries that give an FPU double precision.
const DOUBLE_PRECISION_FEATURES: [&str; 6] =
    ["fp64", "fp-armv8d16", "fp-armv8", "vfp3", "vfp4", "vfp3d16"];

fn main() {
    println!("cargo::rustc-check-cfg=cfg(croc_arm_fpu_f64)");
    println!("cargo::rerun-if-changed=build.rs");
    let var = |name: &str| env::var(name).unwrap_or_default();
    if var("CARGO_CFG_TARGET_ARCH") != "arm" || var("CARGO_CFG_TARGET_ABI") != "eabihf" {
        return;
    }
    if double_precision(
        &var("TARGET"),
        &var("CARGO_CFG_TARGET_FEATURE"),
        &var("CARGO_ENCODED_RUSTFLAGS"),
    ) {
        println!("cargo::rustc-cfg=croc_arm_fpu_f64");
    }
}

/// Whether the FPU of `target`, built with `flags` (cargo's encoded
/// `RUSTFLAGS`, 0x1f-separated) and showing `features`, has double
/// precision.
fn double_precision(target: &str, features: &str, flags: &str) -> bool {
    if features.split(',').any(|f| f == "fp64") {
        return true;
    }
    let flags: Vec<&str> = flags.split('\u{1f}').collect();
    // `-C name=value` or `-Cname=value`, the last one winning as rustc does.
    let codegen = |name: &str| -> Vec<String> {
        let mut out = Vec::new();
        for (i, flag) in flags.iter().enumerate() {
            let value = match flag.strip_prefix("-C") {
                Some("") => flags.get(i + 1).copied().unwrap_or(""),
                Some(rest) => rest,
                None => continue,
            };
            if let Some(v) = value.strip_prefix(name).and_then(|v| v.strip_prefix('=')) {
                out.push(v.to_string());
            }
        }
        out
    };
    let mut double = !target.starts_with("thumbv7em") && !target.starts_with("thumbv8m");
    if let Some(cpu) = codegen("target-cpu").last() {
        let cpu = cpu.as_str();
        double = DOUBLE_PRECISION_CORES.contains(&cpu)
            || cpu.starts_with("cortex-a")
            || (cpu.starts_with("cortex-r") && cpu != "cortex-r4");
    }
    for list in codegen("target-feature") {
        for feature in list.split(',') {
            if let Some(name) = feature.strip_prefix('+') {
                double |= DOUBLE_PRECISION_FEATURES.contains(&name);
            } else if feature == "-fp64" {
                double = false;
            }
        }
    }
    double
}
