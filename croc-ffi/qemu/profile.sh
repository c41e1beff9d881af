#!/usr/bin/env bash
# Turns the profile image's `pc <address> <samples>` lines into a Markdown
# table of where the instructions go, by function (the one the code was
# inlined into, and the innermost source function at that address).
#   bash croc-ffi/qemu/profile.sh IMAGE PROFILE_OUTPUT > TARGET_PROFILE.md
set -euo pipefail
image=$1 samples=$2
total=$(awk '$1 == "pc" { n += $3 } END { print n + 0 }' "$samples")
every=$(awk '$1 == "samples" { print $4 }' "$samples")
resolved=$(mktemp)
trap 'rm -f "$resolved"' EXIT
# For each address: its count, the innermost function, the outermost one.
awk '$1 == "pc" { print "0x" $2 }' "$samples" |
    arm-none-eabi-addr2line -a -f -C -i -e "$image" |
    awk '
        /^0x[0-9a-f]+$/ { if (addr != "") print addr "\t" inner "\t" outer; addr = $0; inner = ""; outer = ""; odd = 1; next }
        { if (odd) { if (inner == "") inner = $0; outer = $0 } odd = !odd }
        END { if (addr != "") print addr "\t" inner "\t" outer }
    ' | sed -E 's/::h[0-9a-f]{16}//g' > "$resolved.names"
awk '$1 == "pc" { print "0x" $2 "\t" $3 }' "$samples" > "$resolved.counts"
paste "$resolved.counts" "$resolved.names" | awk -F'\t' '{ print $2 "\t" $4 "\t" $5 }' > "$resolved"
rm -f "$resolved.names" "$resolved.counts"
table() {
    local column=$1
    awk -F'\t' -v c="$column" -v total="$total" '
        { n[$c] += $1 }
        END { for (f in n) printf "%d\t%s\n", n[f], f }' "$resolved" |
        sort -t$'\t' -k1,1nr | head -25 |
        awk -F'\t' -v total="$total" '{ printf "| %.1f%% | %d | `%s` |\n", 100 * $1 / total, $1, $2 }'
}
cat <<MD
# Where the instructions go on the Cortex-M4F

Written by \`bash croc-ffi/qemu/run.sh --profile\`: every measured call of
the cases in \`croc-ffi/qemu/src/cases.rs\` (cones, solves from given rows,
end to end from contacts) in f32 on QEMU's mps2-an386 with
\`-icount shift=0\`, the program counter sampled by SysTick every
$every ticks (one sample per $((every * 40)) instructions): $total samples.

## By function (what the code was inlined into)

| share | samples | function |
| ---: | ---: | --- |
$(table 3)

## By innermost source function at the sampled address

| share | samples | function |
| ---: | ---: | --- |
$(table 2)
MD
