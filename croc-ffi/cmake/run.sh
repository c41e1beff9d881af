#!/usr/bin/env bash
# libcroc.a built and linked the way a C firmware's CMake project does it
# (croc-ffi/cmake/CMakeLists.txt):
#
#   bash croc-ffi/cmake/run.sh             configure, build and run the host project
#                                          (croc-ffi/c/example.c), then the Cortex-M4F
#                                          firmware image in QEMU (mps2-an386)
#   bash croc-ffi/cmake/run.sh --install   the same, apt-get installing what is missing
#
# Build trees: target/cmake/host and target/cmake/thumb (cargo's target
# directories inside them). The thumb build's cargo is Debian's
# (rustc-web, cargo-web, rust-web-src) with `-Z build-std=core`, in a
# CARGO_HOME of its own, as croc-ffi/qemu/run.sh does.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
install=false
for arg in "$@"; do
    case $arg in
        --install) install=true ;;
        *) echo "usage: $0 [--install]" >&2; exit 2 ;;
    esac
done

# CMake and the cross compiler, a host C compiler and make, and what
# croc-ffi/qemu/run.sh needs (Debian's Rust for the target, QEMU, binutils).
packages="cmake make gcc libc6-dev gcc-arm-none-eabi binutils-arm-none-eabi
          rustc-web cargo-web rust-web-src qemu-system-arm"
# shellcheck disable=SC2086
missing=$(for p in $packages; do dpkg -s "$p" > /dev/null 2>&1 || echo "$p"; done)
if [ -n "$missing" ]; then
    if ! $install; then
        echo "missing Debian packages:" $missing "(run with --install, as root)" >&2
        exit 1
    fi
    apt-get update -qq
    # shellcheck disable=SC2086
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing > /dev/null
fi

out=target/cmake
mkdir -p "$out"
# Configured afresh each time (the cache variables at their defaults, not
# as a previous experiment left them); cargo's target directories stay.
rm -f "$out/host/CMakeCache.txt" "$out/thumb/CMakeCache.txt"
jobs=$(nproc 2> /dev/null || echo 2)

# ---- host: the C example on the library as shipped ---------------------
# The host's cargo: the one on PATH (rustup's), or Debian's.
if command -v cargo > /dev/null 2>&1; then host_cargo=$(command -v cargo); else host_cargo=/usr/bin/cargo; fi
echo "host: configure, build (cargo: $host_cargo), run croc-ffi/c/example.c"
cmake -S croc-ffi/cmake -B "$out/host" -DCMAKE_BUILD_TYPE=Release -DCROC_CARGO="$host_cargo" > "$out/host-configure.log" \
    || { cat "$out/host-configure.log"; echo "configuring the host project failed" >&2; exit 1; }
cmake --build "$out/host" -j "$jobs"
ctest --test-dir "$out/host" --output-on-failure

# ---- thumbv7em: the firmware image -------------------------------------
echo "thumbv7em-none-eabihf: configure, build, run the firmware in QEMU"
cargo_home="${XDG_CACHE_HOME:-$HOME/.cache}/croc-thumbv7em-cargo"
cmake -S croc-ffi/cmake -B "$out/thumb" -DCMAKE_BUILD_TYPE=MinSizeRel \
    -DCMAKE_TOOLCHAIN_FILE="$root/croc-ffi/cmake/toolchain-arm-none-eabi.cmake" \
    -DCROC_CARGO=/usr/bin/cargo \
    "-DCROC_CARGO_ENV=RUSTC=/usr/bin/rustc;RUSTDOC=/usr/bin/rustdoc;RUSTC_BOOTSTRAP=1;CARGO_HOME=$cargo_home" \
    "-DCROC_CARGO_FLAGS=-Z;build-std=core" > "$out/thumb-configure.log" \
    || { cat "$out/thumb-configure.log"; echo "configuring the firmware project failed" >&2; exit 1; }
cmake --build "$out/thumb" -j "$jobs"

image="$out/thumb/croc_firmware.elf"
echo "sections of $image:"
arm-none-eabi-size -A "$image" | awk '$1 ~ /^\.(vectors|text|rodata|ARM\.exidx|data|bss|stack)$/ {
    printf "  %-10s %8d bytes at 0x%08x\n", $1, $2, $3 }'
# f32 all the way: on this FPU a double-precision operation is a call to
# the soft-float library.
if arm-none-eabi-nm "$image" | grep -E '__aeabi_(d[a-z]+|f2d|d2f|[lu]?[il]2d)\b'; then
    echo "the firmware links double-precision soft-float routines" >&2; exit 1
fi

log="$out/firmware.txt"
status=0
timeout 120 qemu-system-arm -M mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -kernel "$image" > "$log" 2>&1 < /dev/null || status=$?
cat "$log"
if [ "$status" -ne 0 ]; then
    [ "$status" -eq 124 ] && echo "QEMU timed out" >&2
    echo "the firmware exited with status $status in QEMU" >&2; exit 1
fi
# The answers the firmware must have printed (it also checks them itself).
expected=(
    "answer capture_slow ok feasible"
    "answer capture_fast ok infeasible"
    "refused capture_on_transition_variant variant_mismatch"
    "cone double_support ok"
    "cone single_support ok"
    "cone step_ahead ok"
    "refused cone_in_4_rows capacity"
    "answer walking_step_cone_rows ok feasible"
    "answer walking_step_contacts ok feasible"
    "firmware: every answer as expected"
)
for line in "${expected[@]}"; do
    if ! grep -qE "^$line( |\$)" "$log"; then
        echo "the firmware did not print: $line" >&2; exit 1
    fi
done
echo "the firmware printed ${#expected[@]} expected lines and exited 0"
