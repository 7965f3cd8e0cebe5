#!/usr/bin/env bash
# The generated f32 C of the shipped flight controllers on a Cortex-M4F: cross-compiled with
# Debian's arm-none-eabi toolchain, run under QEMU's mps2-an386 with semihosting on a few
# hundred points, and compared with the same C compiled for the host. Prints flash (-O2 and
# -Os), RAM, the worst stack and the instructions per evaluation (docs/EMBEDDED.md). Called
# from .ci/run; installs the toolchain if missing.
set -euo pipefail
cd "$(dirname "$0")/../.."
repo=$PWD
here=$repo/scripts/embedded
n_points=${N_POINTS:-300}

if ! command -v arm-none-eabi-gcc >/dev/null || ! command -v qemu-system-arm >/dev/null \
    || [ ! -e /usr/lib/arm-none-eabi/newlib/thumb/v7e-m+fp/hard/librdimon.a ]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
        gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm >/dev/null
fi

cargo build --quiet --bin fuzzy
fuzzy=${CARGO_TARGET_DIR:-$repo/target}/debug/fuzzy
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

target_flags=(-std=c99 -O2 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
status=0
printf '%-12s %9s %9s %6s %6s %6s %8s  %s\n' system '.text-O2' '.text-Os' .data .bss stack 'insn/ev' result
for spec in "t1_fpd quad-demo/controllers/t1_fpd.fz" \
    "it2_fpd_km quad-demo/controllers/it2_fpd.fz --reducer km" \
    "it2_fpd_bmm quad-demo/controllers/it2_fpd.fz --reducer bmm"; do
    read -r name file extra <<<"$spec"
    dir=$work/$name
    mkdir -p "$dir"
    # shellcheck disable=SC2086 # $extra is an option and its value
    "$fuzzy" codegen "$file" --lang c --float f32 --name "$name" $extra -o "$dir" 2>/dev/null
    upper=$(echo "$name" | tr a-z A-Z)

    # Host: seeded points (inside, at the ends, outside), their f32 bits, and the outputs.
    cat >"$dir/host.c" <<C
#include <stdio.h>
#include <stdint.h>
#include <string.h>
#include "$name.h"
static uint32_t bits(float v) { uint32_t b; memcpy(&b, &v, 4); return b; }
int main(void) {
    uint64_t s = 0x9E3779B97F4A7C15u;
    FILE *p = fopen("points.h", "w"), *e = fopen("expected.txt", "w");
    fprintf(p, "static const uint32_t points[$n_points][${upper}_INPUTS] = {\n");
    for (int j = 0; j < $n_points; j++) {
        float x[${upper}_INPUTS], y[${upper}_OUTPUTS];
        fprintf(p, "{");
        for (int i = 0; i < ${upper}_INPUTS; i++) {
            s = s * 6364136223846793005u + 1442695040888963407u;
            double u = (double)(s >> 11) / 9007199254740992.0, r = (double)(j % 10) / 10.0;
            float lo = ${name}_input_min[i], hi = ${name}_input_max[i], span = hi - lo;
            x[i] = r < 0.8 ? lo + span * (float)u : r < 0.9 ? (u < 0.5 ? lo : hi)
                 : (u < 0.5 ? lo - span * (float)u : hi + span * (float)u);
            fprintf(p, "0x%08lxu,", (unsigned long)bits(x[i]));
        }
        fprintf(p, "},\n");
        ${name}_eval(x, y);
        for (int k = 0; k < ${upper}_OUTPUTS; k++) fprintf(e, "%08lx\n", (unsigned long)bits(y[k]));
    }
    fprintf(p, "};\n");
    fclose(p); fclose(e);
    return 0;
}
C
    (cd "$dir" && cc -std=c99 -O2 -o host host.c "$name.c" -lm && ./host)

    # Target: the same points through the cross-compiled code, outputs as bits on stdout;
    # then the instructions per evaluation, counted by SysTick under -icount (below).
    cat >"$dir/target.c" <<C
#include <stdio.h>
#include <stdint.h>
#include <string.h>
#include "$name.h"
#include "points.h"
#define SYST_CSR (*(volatile uint32_t *)0xE000E010)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018)
/* SysTick on the processor clock, counting down from 2^24 - 1. */
static void start(void) { SYST_RVR = 0xFFFFFFu; SYST_CVR = 0; SYST_CSR = 5; }
static uint32_t elapsed(uint32_t from) { return (from - SYST_CVR) & 0xFFFFFFu; }
/* A call with eval's signature that does nothing: the loop's own cost. */
__attribute__((noinline)) static void noop(const float *in, float *out) {
    __asm volatile("" : : "r"(in), "r"(out) : "memory");
}
static float xs[$n_points][${upper}_INPUTS];
int main(void) {
    for (int j = 0; j < $n_points; j++) {
        float y[${upper}_OUTPUTS];
        memcpy(xs[j], points[j], sizeof xs[j]);
        ${name}_eval(xs[j], y);
        for (int k = 0; k < ${upper}_OUTPUTS; k++) {
            uint32_t b; memcpy(&b, &y[k], 4); printf("%08lx\n", (unsigned long)b);
        }
    }
    /* Calibration: 2 * 100000 + 2 instructions of known count. */
    start();
    uint32_t t0 = SYST_CVR;
    __asm volatile("movw r0, #34464\n movt r0, #1\n 1: subs r0, r0, #1\n bne 1b" : : : "r0", "cc");
    uint32_t calib = elapsed(t0);
    float y[${upper}_OUTPUTS];
    t0 = SYST_CVR;
    for (int j = 0; j < $n_points; j++) noop(xs[j], y);
    uint32_t base = elapsed(t0);
    t0 = SYST_CVR;
    for (int j = 0; j < $n_points; j++) ${name}_eval(xs[j], y);
    uint32_t run = elapsed(t0);
    printf("# ticks %lu %lu %lu\n", (unsigned long)calib, (unsigned long)base, (unsigned long)run);
    return 0;
}
C
    (cd "$dir" && arm-none-eabi-gcc "${target_flags[@]}" -fstack-usage -fcallgraph-info=su -c "$name.c" -o "$name.o" \
        && arm-none-eabi-gcc "${target_flags[@]}" -Os -c "$name.c" -o "$name.os.o" \
        && arm-none-eabi-gcc "${target_flags[@]}" --specs=rdimon.specs -nostartfiles \
            -T "$here/mps2_an386.ld" -o target.elf "$here/startup.c" target.c "$name.o" -lm)
    # -icount shift=0: the virtual clock advances 1 ns per instruction, so SysTick (on the
    # processor clock, derived from the virtual one) counts instructions; the calibration
    # loop gives instructions per tick.
    timeout 300 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none -icount shift=0 \
        -semihosting-config enable=on,target=native -kernel "$dir/target.elf" >"$dir/run.txt"
    grep -v '^#' "$dir/run.txt" >"$dir/got.txt"
    read -r _ _ calib base run < <(grep '^# ticks' "$dir/run.txt")
    insns=$(python3 -c "print(round(($run - $base) * 200002 / $calib / $n_points))")

    read -r text data bss _ < <(arm-none-eabi-size "$dir/$name.o" | tail -1)
    read -r text_os _ < <(arm-none-eabi-size "$dir/$name.os.o" | tail -1)
    # Worst stack: the deepest path of frames from eval in GCC's call graph
    # (-fcallgraph-info=su; the generated code calls nothing outside the file but libm).
    stack=$(python3 - "$dir/$name.ci" "${name}_eval" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
size, calls = {}, {}
for title, label in re.findall(r'node: \{ title: "([^"]+)" label: "([^"]*)"', text):
    m = re.search(r'(\d+) bytes', label)
    size[title] = int(m.group(1)) if m else 0
for a, b in re.findall(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', text):
    calls.setdefault(a, []).append(b)
def worst(f, seen=()):
    if f in seen:
        return float("inf")
    return size.get(f, 0) + max((worst(g, seen + (f,)) for g in calls.get(f, [])), default=0)
print(worst(sys.argv[2]))
PY
)
    result=$(python3 - "$dir/expected.txt" "$dir/got.txt" <<'PY'
import struct, sys
want = [int(l, 16) for l in open(sys.argv[1]) if l.strip()]
got = [int(l, 16) for l in open(sys.argv[2]) if l.strip()]
f = lambda b: struct.unpack("<f", struct.pack("<I", b))[0]
if len(want) != len(got):
    print(f"FAIL: {len(got)} outputs, expected {len(want)}"); sys.exit()
same = sum(a == b for a, b in zip(want, got))
worst = 0.0
for a, b in zip(want, got):
    x, y = f(a), f(b)
    if a == b or (x != x and y != y):
        continue
    d = float("inf") if (x != x) != (y != y) else abs(x - y) / max(1.0, abs(x), abs(y))
    worst = max(worst, d)
print(("ok" if worst <= 1e-4 else "FAIL") + f": {same}/{len(want)} bit for bit with the host, largest difference {worst:.3g}")
PY
)
    printf '%-12s %9s %9s %6s %6s %6s %8s  %s\n' "$name" "$text" "$text_os" "$data" "$bss" "$stack" "$insns" "$result"
    case $result in ok*) ;; *) status=1 ;; esac
done
exit $status
