#!/usr/bin/env bash
# Turns the profile image's `pc <call> <address> <samples>` lines into a
# Markdown page of where the instructions go, for each kind of call (cones,
# solves from given rows, end to end), by function: the one the code was
# inlined into, and the innermost source function at that address.
#   bash croc-ffi/qemu/profile.sh IMAGE PROFILE_OUTPUT > TARGET_PROFILE.md
set -euo pipefail
image=$1 samples=$2
every=$(awk '$1 == "samples" { print $4 }' "$samples")
resolved=$(mktemp)
trap 'rm -f "$resolved" "$resolved".*' EXIT
# For each sample line: call, count, innermost function, outermost one.
awk '$1 == "pc" { print $2 "\t" $4 }' "$samples" > "$resolved.counts"
awk '$1 == "pc" { print "0x" $3 }' "$samples" |
    arm-none-eabi-addr2line -a -f -C -i -e "$image" |
    awk '
        /^0x[0-9a-f]+$/ { if (addr != "") print inner "\t" outer; addr = $0; inner = ""; outer = ""; odd = 1; next }
        { if (odd) { if (inner == "") inner = $0; outer = $0 } odd = !odd }
        END { if (addr != "") print inner "\t" outer }
    ' | sed -E 's/::h[0-9a-f]{16}//g' > "$resolved.names"
paste "$resolved.counts" "$resolved.names" > "$resolved"
table() {
    local call=$1 column=$2 total
    total=$(awk -F'\t' -v k="$call" '$1 == k { n += $2 } END { print n + 0 }' "$resolved")
    awk -F'\t' -v k="$call" -v c="$column" '$1 == k { n[$c] += $2 } END { for (f in n) printf "%d\t%s\n", n[f], f }' "$resolved" |
        sort -t$'\t' -k1,1nr | head -15 |
        awk -F'\t' -v total="$total" '{ printf "| %.1f%% | %d | `%s` |\n", 100 * $1 / total, $1, $2 }'
}
count() { awk -F'\t' -v k="$1" '$1 == k { n += $2 } END { print n + 0 }' "$resolved"; }
cat <<MD
# Where the instructions go on the Cortex-M4F

Written by \`bash croc-ffi/qemu/run.sh --profile\`. It covers every
measured call of the cases in \`croc-ffi/qemu/src/cases.rs\`, in f32 at
opt-level 2 on QEMU's mps2-an386 with \`-icount shift=0\`. SysTick samples
the program counter every $every ticks, one sample per $((every * 40))
instructions. The calls are split by kind: the cones alone, the solves
from given cone rows, and end to end (the cones and a solve in one call).
In each table, a function's share counts only the code compiled into it,
not the functions it calls.
MD
for call in cone solve end_to_end; do
    cat <<MD

## \`$call\`: $(count "$call") samples

By function (what the code was inlined into):

| share | samples | function |
| ---: | ---: | --- |
$(table "$call" 4)

By innermost source function at the sampled address:

| share | samples | function |
| ---: | ---: | --- |
$(table "$call" 3)
MD
done
