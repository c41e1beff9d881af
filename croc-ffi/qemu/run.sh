#!/usr/bin/env bash
# The kernel on an emulated Cortex-M4F (QEMU mps2-an386, thumbv7em-none-eabihf)
# in f32, and on an emulated Cortex-M7 (mps2-an500, its double-precision FPU)
# in f64:
#
#   bash croc-ffi/qemu/run.sh             build, run in QEMU, compare the answers
#                                         with the host's, check croc-ffi/qemu/budgets
#   bash croc-ffi/qemu/run.sh --install   the same, apt-get installing what is missing
#   bash croc-ffi/qemu/run.sh --profile   also the PC-sampling profile, rewriting
#                                         tests/results/TARGET_PROFILE.md
#   bash croc-ffi/qemu/run.sh --fit       also fit the worst-case bounds again on
#                                         the fit seed's stances, rewriting
#                                         croc-ffi/qemu/bounds (numpy and scipy,
#                                         pinned, in a virtualenv of target/)
#
# The target's `core` is built from source (-Z build-std) by Debian's rustc-web
# and cargo-web 1.96 with rust-web-src (rustup cannot download the target here),
# in a CARGO_HOME of their own; QEMU runs with -icount shift=0, so every count
# is the same on any machine under any load. Writes target/qemu/{host,target}.txt
# and target/qemu/figures.md.
set -euo pipefail
cd "$(dirname "$0")/../.."
install=false profile=false fit=false
for arg in "$@"; do
    case $arg in
        --install) install=true ;;
        --profile) profile=true ;;
        --fit) fit=true ;;
        *) echo "usage: $0 [--install] [--profile] [--fit]" >&2; exit 2 ;;
    esac
done

packages="rustc-web cargo-web rust-web-src qemu-system-arm binutils-arm-none-eabi"
missing=$(for p in $packages; do dpkg -s "$p" > /dev/null 2>&1 || echo "$p"; done)
if [ -n "$missing" ]; then
    if ! $install; then
        echo "missing Debian packages: $missing (run with --install, as root)" >&2
        exit 1
    fi
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing > /dev/null
fi

out=target/qemu
mkdir -p "$out"
target=thumbv7em-none-eabihf
# Debian's toolchain, not rustup's shims on PATH.
thumb_cargo() {
    CARGO_HOME="${XDG_CACHE_HOME:-$HOME/.cache}/croc-thumbv7em-cargo" \
    RUSTC_BOOTSTRAP=1 RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc \
    CARGO_TARGET_THUMBV7EM_NONE_EABIHF_LINKER=arm-none-eabi-ld \
    CARGO_TARGET_THUMBV7EM_NONE_EABIHF_RUSTFLAGS="-C linker-flavor=ld ${THUMB_RUSTFLAGS:-}" \
        /usr/bin/cargo build --release -q -Z build-std=core --target "$target" "$@"
}
# The same toolchain as a plain stable compiler sees it: no RUSTC_BOOTSTRAP,
# no -Z flag, the target's `core` from a sysroot (as `rustup target add`
# installs it; built here once by thumb_cargo, since rustup cannot download
# it). A stable rustc shows no FPU target feature (`rustc --print cfg`), so
# this route proves the kernel takes the FPU's square root without them.
stable_cargo() {
    env -u RUSTC_BOOTSTRAP \
    CARGO_HOME="${XDG_CACHE_HOME:-$HOME/.cache}/croc-thumbv7em-cargo" \
    RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc \
    CARGO_TARGET_THUMBV7EM_NONE_EABIHF_LINKER=arm-none-eabi-ld \
    CARGO_TARGET_THUMBV7EM_NONE_EABIHF_RUSTFLAGS="-C linker-flavor=ld --sysroot $PWD/$out/sysroot" \
        /usr/bin/cargo build --release -q --target "$target" "$@"
}
# vsqrt_count IMAGE PRECISION: the FPU's square roots in the image.
vsqrt_count() {
    arm-none-eabi-objdump -d "$1" | grep -cE "vsqrt\.$2\b" || true
}
# qemu IMAGE [MACHINE CPU]
qemu() {
    timeout 600 qemu-system-arm -M "${2:-mps2-an386}" -cpu "${3:-cortex-m4}" -icount shift=0 \
        -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native -kernel "$1"
}

echo "host: the answers of the cases in f32"
cargo run --release -q --manifest-path croc-ffi/qemu/Cargo.toml --target-dir target/qemu-host > "$out/host.txt"

echo "target: the image (croc-ffi/qemu) for $target"
# One target directory for every thumb build: the `core` they build from
# source is shared between those of one profile.
thumb="$out/thumb"
thumb_cargo --manifest-path croc-ffi/qemu/Cargo.toml --target-dir "$thumb"
image="$thumb/$target/release/croc-qemu"
qemu "$image" > "$out/target.txt" || { cat "$out/target.txt"; echo "the image failed in QEMU" >&2; exit 1; }
if [ "$(vsqrt_count "$image" f32)" -eq 0 ]; then
    echo "the image takes no square root on the FPU (no vsqrt.f32): libm's software one is linked" >&2; exit 1
fi

# The answers: cones (a digest of every bit of their rows) and solves.
grep -E '^(cone|answer) ' "$out/host.txt" > "$out/host.answers"
grep -E '^(cone|answer) ' "$out/target.txt" > "$out/target.answers"
if ! diff -u "$out/host.answers" "$out/target.answers"; then
    echo "the target's answers differ from the host's" >&2; exit 1
fi
echo "target and host agree bit for bit on $(wc -l < "$out/host.answers") cones and answers"
# Answers that must agree within a run (stances.rs: a solve from rows and
# from contacts, a search and the candidate it names).
if grep -h '^mismatch ' "$out/host.txt" "$out/target.txt"; then
    echo "answers of the random stances that must agree do not" >&2; exit 1
fi

if $fit; then
    echo "fit: the bounds on the fit seed's stances (M4F in f32, M7 in f64)"
    thumb_cargo --manifest-path croc-ffi/qemu/Cargo.toml --features fit --target-dir "$out/thumb-fit"
    qemu "$out/thumb-fit/$target/release/croc-qemu" > "$out/fit-m4.txt"
    THUMB_RUSTFLAGS="-C target-cpu=cortex-m7" thumb_cargo --manifest-path croc-ffi/qemu/Cargo.toml \
        --features fit,f64 --target-dir "$out/thumb-m7-fit"
    qemu "$out/thumb-m7-fit/$target/release/croc-qemu" mps2-an500 cortex-m7 > "$out/fit-m7.txt"
    venv="$out/fit-venv"
    [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
    "$venv/bin/pip" install -q -r croc-ffi/qemu/fit-requirements.txt
    "$venv/bin/python" croc-ffi/qemu/bounds.py fit "$out/fit-m4.txt" "$out/fit-m7.txt" > "$out/bounds"
    mv "$out/bounds" croc-ffi/qemu/bounds
    echo "wrote croc-ffi/qemu/bounds"
fi

# The random stances (croc-ffi/qemu/src/stances.rs): every call within
# its bound (croc-ffi/qemu/bounds), with what they cost.
if ! python3 croc-ffi/qemu/bounds.py check m4 "$out/target.txt" > "$out/stances-m4.md"; then
    cat "$out/stances-m4.md"; echo "a call on the M4F is over its worst-case bound" >&2; exit 1
fi
echo "the random stances on the M4F (every call within its bound):"
cat "$out/stances-m4.md"

echo "stable route: the same image from a plain stable compiler and a sysroot"
# The sysroot: the core and compiler_builtins thumb_cargo builds from source,
# where `rustup target add` would put them.
sysroot_lib="$out/sysroot/lib/rustlib/$target/lib"
if [ ! -f "$sysroot_lib/.built" ]; then
    # (and nothing built against an older one: cargo does not see a sysroot change)
    rm -rf "$out/sysroot" "$out/sysroot-build" "$out/thumb-stable"
    # With bitcode, as rustup's are: the image is linked with fat LTO.
    THUMB_RUSTFLAGS="-C embed-bitcode=yes" thumb_cargo --manifest-path croc-kernel/Cargo.toml \
        --target-dir "$out/sysroot-build"
    mkdir -p "$sysroot_lib"
    for crate in core compiler_builtins rustc_std_workspace_core; do
        cp "$out/sysroot-build/$target/release/deps/lib$crate"-*.rlib "$sysroot_lib/" 2> /dev/null || true
    done
    ls "$sysroot_lib"/libcore-*.rlib > /dev/null || { echo "no core was built for the sysroot" >&2; exit 1; }
    touch "$sysroot_lib/.built"
fi
shown=$(env -u RUSTC_BOOTSTRAP /usr/bin/rustc --print cfg --target "$target" | grep -c '^target_feature' || true)
if [ "$shown" -ne 0 ]; then
    echo "the stable route shows $shown target features: it does not test what a stable compiler sees" >&2; exit 1
fi
stable_cargo --manifest-path croc-ffi/qemu/Cargo.toml --target-dir "$out/thumb-stable"
stable_image="$out/thumb-stable/$target/release/croc-qemu"
stable_roots=$(vsqrt_count "$stable_image" f32)
if [ "$stable_roots" -eq 0 ]; then
    echo "the stable build takes no square root on the FPU (no vsqrt.f32): libm's software one is linked" >&2; exit 1
fi
qemu "$stable_image" > "$out/target-stable.txt" || { cat "$out/target-stable.txt"; echo "the stable image failed in QEMU" >&2; exit 1; }
grep -E '^(cone|answer) ' "$out/target-stable.txt" > "$out/target-stable.answers"
if ! diff -u "$out/host.answers" "$out/target-stable.answers"; then
    echo "the stable build's answers differ from the host's" >&2; exit 1
fi
echo "the stable build: $stable_roots vsqrt.f32 in the image (the Debian route's: $(vsqrt_count "$image" f32)), the same answers"
sed -n 's/^figure /figure stable\//p' "$out/target-stable.txt" > "$out/figures-stable.txt"
# The C ABI answers as the Rust API does, bit for bit.
awk '
    $3 == "end_to_end" { rust[$2] = $5 " " $6 " " $7 " " $8 }
    $3 == "c_abi" { c[$2] = $5 " " $6 " " $7 " " $8 }
    END {
        for (k in c) { n++; if (!(k in rust) || rust[k] != c[k]) { printf "%s: C ABI %s, Rust %s\n", k, c[k], rust[k]; bad = 1 } }
        if (bad || n == 0) exit 1
        printf "the C ABI answers as the Rust API on %d cases\n", n
    }' "$out/target.answers" || { echo "the C ABI and the Rust API disagree" >&2; exit 1; }

echo "Cortex-M7 (mps2-an500): the cases in f64 on its double-precision FPU"
cargo run --release -q --manifest-path croc-ffi/qemu/Cargo.toml --features f64 --target-dir target/qemu-host > "$out/host-f64.txt"
# target-cpu=cortex-m7: the FPv5 double-precision FPU (the target's default
# is the M4F's single-precision one). Its own target directory: other flags.
THUMB_RUSTFLAGS="-C target-cpu=cortex-m7" thumb_cargo --manifest-path croc-ffi/qemu/Cargo.toml \
    --features f64 --target-dir "$out/thumb-m7"
image_m7="$out/thumb-m7/$target/release/croc-qemu"
# Double precision on the FPU: no soft-float routine is linked.
if arm-none-eabi-nm "$image_m7" | grep -E '__aeabi_(d[a-z]+|f2d|d2f)\b'; then
    echo "the f64 image calls soft-float double-precision routines" >&2; exit 1
fi
# The square root on the FPU too (vsqrt.f64, where build.rs sees the M7).
if [ "$(vsqrt_count "$image_m7" f64)" -eq 0 ]; then
    echo "the f64 image takes no square root on the FPU (no vsqrt.f64)" >&2; exit 1
fi
qemu "$image_m7" mps2-an500 cortex-m7 > "$out/target-m7.txt" || { cat "$out/target-m7.txt"; echo "the f64 image failed in QEMU" >&2; exit 1; }
grep -E '^(cone|answer) ' "$out/host-f64.txt" > "$out/host-f64.answers"
grep -E '^(cone|answer) ' "$out/target-m7.txt" > "$out/target-m7.answers"
if ! diff -u "$out/host-f64.answers" "$out/target-m7.answers"; then
    echo "the Cortex-M7's f64 answers differ from the host's" >&2; exit 1
fi
echo "target (M7, f64) and host agree bit for bit on $(wc -l < "$out/host-f64.answers") cones and answers"
if grep -h '^mismatch ' "$out/host-f64.txt" "$out/target-m7.txt"; then
    echo "answers of the random stances that must agree do not (f64)" >&2; exit 1
fi
if ! python3 croc-ffi/qemu/bounds.py check m7 "$out/target-m7.txt" > "$out/stances-m7.md"; then
    cat "$out/stances-m7.md"; echo "a call on the M7 is over its worst-case bound" >&2; exit 1
fi
echo "the random stances on the M7 (every call within its bound):"
cat "$out/stances-m7.md"
# The f64 figures, named m7/...
sed -n 's/^figure /figure m7\//p' "$out/target-m7.txt" > "$out/figures-m7.txt"

echo "sizes: the firmware example and the C library for $target"
sizes="$out/sizes.txt"
: > "$sizes"
# Bytes of each kind of section in the object of crate $2 inside archive $1.
section_sizes() {
    local lib=$1 name=$2 label=$3 dir
    dir=$(mktemp -d)
    (cd "$dir" && ar x "$OLDPWD/$lib" && arm-none-eabi-size -A ./*"$name"*.o) | awk -v label="$label" '
        $1 ~ /^\.text/ { text += $2 } $1 ~ /^\.rodata/ { rodata += $2 }
        $1 ~ /^\.data/ { data += $2 } $1 ~ /^\.bss/ { bss += $2 }
        END { printf "figure size/%s text=%d rodata=%d data=%d bss=%d\n", label, text, rodata, data, bss }' >> "$sizes"
    rm -rf "$dir"
}
# The firmware example at its own opt-level ("s": small) and at the
# image's (2: fast), rows given and cones from contacts.
for opt in s 2; do
  for features in "" contacts; do
    label="firmware/${features:-rows}"
    if [ "$opt" = 2 ]; then label="$label/o2"; fi
    # (Each build replaces the archive, which is measured before the next.)
    CARGO_PROFILE_RELEASE_OPT_LEVEL=$opt thumb_cargo --manifest-path croc-ffi/firmware/Cargo.toml ${features:+--features $features} --target-dir "$thumb"
    lib="$thumb/$target/release/libcroc_firmware.a"
    section_sizes "$lib" croc_firmware "$label"
    # f32 all the way: a double-precision operation on this FPU is a call
    # to the soft-float library (__aeabi_dadd, __aeabi_dmul, ...).
    if arm-none-eabi-nm -u "$lib" 2> /dev/null | grep -E '__aeabi_(d[a-z]+|f2d|d2f)\b'; then
        echo "double-precision arithmetic in the f32 firmware example ($label)" >&2; exit 1
    fi
  done
done
# The C library as a firmware links it: the sections ld keeps (--gc-sections)
# from the entry points a program calls, for three builds of libcroc.a.
linked_sizes() {
    local lib=$1 label=$2 dir roots=()
    shift 2
    for symbol in "$@"; do roots+=(-u "$symbol"); done
    dir=$(mktemp -d)
    arm-none-eabi-ld --gc-sections -e "$1" "${roots[@]}" "$lib" -o "$dir/linked.elf"
    arm-none-eabi-size -A "$dir/linked.elf" | awk -v label="$label" '
        $1 ~ /^\.text/ { text += $2 } $1 ~ /^\.rodata/ { rodata += $2 }
        $1 ~ /^\.data/ { data += $2 } $1 ~ /^\.bss/ { bss += $2 }
        END { printf "figure size/%s text=%d rodata=%d data=%d bss=%d\n", label, text, rodata, data, bss }' >> "$sizes"
    rm -rf "$dir"
}
f32_calls="croc_solve_f32 croc_solver_init_f32 croc_solver_bytes_f32 croc_solver_align croc_variant_by_name croc_status_name"
lib="$thumb/$target/release/libcroc.a"
# solver_bytes LABEL: the solver memory the croc_config.h of build LABEL
# gives, for each float type the build has. Each build writes its own
# (CROC_CONFIG_DIR): the copy beside libcroc.a is that of the last build
# whose build script ran, and a build cargo finds fresh runs none.
config="$PWD/$out/config"
solver_bytes() {
    awk -v label="$1" '$1 == "#define" && $2 ~ /^CROC_SOLVER_BYTES_F(32|64)$/ {
        printf "figure size/solver/%s/%s bytes=%d\n", label, tolower(substr($2, 19)), $3 }' \
        "$config/$1/croc_config.h" >> "$sizes"
}
# The one-variant builds have the walking step's capacities: 512 rows,
# 3 phases, cones of 64 rows, 96 rays.
for features in f32 f32,contacts; do
    label="one_variant_f32_$([ "$features" = f32 ] && echo rows || echo contacts)"
    CROC_VARIANTS=c0_dc0_dc1_c1 CROC_MAX_ROWS=512 CROC_MAX_PHASES=3 CROC_MAX_CONE_ROWS=64 CROC_MAX_RAYS=96 \
        CROC_CONFIG_DIR="$config/$label" thumb_cargo --manifest-path croc-ffi/staticlib/Cargo.toml \
        --no-default-features --features "$features" --target-dir "$thumb"
    # shellcheck disable=SC2086
    linked_sizes "$lib" "libcroc/$label" $f32_calls
    solver_bytes "$label"
done
CROC_CONFIG_DIR="$config/everything" thumb_cargo --manifest-path croc-ffi/staticlib/Cargo.toml --target-dir "$thumb"
solver_bytes everything
# Everything: every entry point of the default build (34 variants, f32
# and f64, contacts, angular momentum).
# shellcheck disable=SC2046
linked_sizes "$lib" libcroc/everything $(arm-none-eabi-nm --defined-only --format=just-symbols "$lib" 2> /dev/null | grep -E '^croc_' | sort -u)
section_sizes "$lib" croc "libcroc/archive"
cat "$sizes"

# Budgets: every line of croc-ffi/qemu/budgets names a figure that must have
# been measured, and its limits.
grep -hE '^figure ' "$out/target.txt" "$out/figures-m7.txt" "$out/figures-stable.txt" "$sizes" > "$out/figures.txt"
awk '
    NR == FNR {
        key = $2
        for (i = 3; i <= NF; i++) { split($i, kv, "="); got[key, kv[1]] = kv[2] }
        seen[key] = 1
        next
    }
    /^#/ || NF == 0 { next }
    {
        key = $1
        if (!(key in seen)) { printf "budget %s: no such figure was measured\n", key; bad = 1; next }
        for (i = 2; i <= NF; i++) {
            split($i, kv, "<=")
            if (!((key, kv[1]) in got)) { printf "budget %s: no %s measured\n", key, kv[1]; bad = 1 }
            else if (got[key, kv[1]] + 0 > kv[2] + 0) {
                printf "over budget: %s %s = %d > %d\n", key, kv[1], got[key, kv[1]], kv[2]; bad = 1
            }
        }
        checked++
    }
    END { if (bad) exit 1; printf "%d budgets met\n", checked }
' "$out/figures.txt" croc-ffi/qemu/budgets

if $profile; then
    echo "profile: PC samples of every measured call"
    thumb_cargo --manifest-path croc-ffi/qemu/Cargo.toml --features profile --target-dir "$out/thumb-profile"
    pimage="$out/thumb-profile/$target/release/croc-qemu"
    qemu "$pimage" > "$out/profile.txt"
    bash croc-ffi/qemu/profile.sh "$pimage" "$out/profile.txt" > tests/results/TARGET_PROFILE.md
    echo "wrote tests/results/TARGET_PROFILE.md"
fi
