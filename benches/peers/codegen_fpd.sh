#!/usr/bin/env bash
# Generated C beside the plain C loops on the FPD: `fuzzy codegen --lang c` (f64) of the
# shipped T1 FPD and IT2 FPD (its own BMM(0.3)), compiled -O3 -march=native like
# plain_fpd.c, on the same seeded points; batch (`NAME_eval_batch` over columns) and one call
# at a time (`NAME_eval` per point, the generated file compiled apart so the call is not
# inlined). Interleaved rounds with plain_fpd, pinned, thread CPU time; the outputs are
# checked against plain_fpd's (1e-12), and the "Generated C" section of BENCHMARKS.md is
# rewritten.
#
#   bash benches/peers/codegen_fpd.sh
# Env: N_FPD (1000000), REPS (5), ROUNDS (5), PIN_CPU (the last CPU; empty for none), FUZZY,
#      PEERS_WORK (target/peers; this script uses its codegen_fpd/), BENCHMARKS (BENCHMARKS.md).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
HERE=$ROOT/benches/peers
N_FPD=${N_FPD:-1000000}
REPS=${REPS:-5}
ROUNDS=${ROUNDS:-5}
WORK=${PEERS_WORK:-$ROOT/target/peers}/codegen_fpd
BENCHMARKS=${BENCHMARKS:-$ROOT/BENCHMARKS.md}
PIN_CPU=${PIN_CPU-$(( $(nproc) - 1 ))}
pin() { if [ -n "$PIN_CPU" ]; then taskset -c "$PIN_CPU" "$@"; else "$@"; fi; }
rm -rf "$WORK"
mkdir -p "$WORK/out" "$WORK/bin" "$WORK/gen"

python3 - "$WORK" "$N_FPD" <<'PYEOF'
import random, struct, sys
d, n = sys.argv[1], int(sys.argv[2])
rng = random.Random(20261213)
e = [rng.uniform(-1, 1) for _ in range(n)]
de = [rng.uniform(-1, 1) for _ in range(n)]
open(d + "/fpd_points.bin", "wb").write(struct.pack("<%dd" % (2 * n), *e, *de))
PYEOF

# The generator (a debug build is enough: only its output is timed); FUZZY names a built one.
if [ -z "${FUZZY:-}" ]; then
  cargo build --quiet --bin fuzzy --manifest-path "$ROOT/Cargo.toml"
  FUZZY=${CARGO_TARGET_DIR:-$ROOT/target}/debug/fuzzy
fi
"$FUZZY" codegen "$ROOT/quad-demo/controllers/t1_fpd.fz" --lang c --name t1_fpd -o "$WORK/gen" 2>/dev/null
"$FUZZY" codegen "$ROOT/quad-demo/controllers/it2_fpd.fz" --lang c --name it2_fpd_bmm -o "$WORK/gen" 2>/dev/null
cat >"$WORK/gen/harness.c" <<'C'
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "t1_fpd.h"
#include "it2_fpd_bmm.h"
typedef void (*eval_fn)(const double *, double *);
typedef void (*batch_fn)(size_t, const double *const *, double *const *);
static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}
static void run(const char *dir, const char *name, eval_fn eval, batch_fn batch, const double *e, const double *de, size_t n, int reps) {
    double *u = malloc(n * sizeof(double)), *t = malloc(reps * sizeof(double));
    const double *in[2] = {e, de};
    double *out[1] = {u};
    for (int mode = 0; mode < 2; mode++) {
        for (int r = 0; r < reps; r++) {
            double start = now();
            if (mode == 0) {
                batch(n, in, out);
            } else {
                for (size_t i = 0; i < n; i++) {
                    double x[2] = {e[i], de[i]};
                    eval(x, &u[i]);
                }
            }
            t[r] = (now() - start) * 1e9 / n;
        }
        qsort(t, reps, sizeof(double), cmp);
        printf("RESULT gen %s %s %zu %.3f\n", name, mode == 0 ? "batch" : "single", n, t[reps / 2]);
        char path[4096];
        snprintf(path, sizeof path, "%s/out/gen_%s_%s.bin", dir, name, mode == 0 ? "batch" : "single");
        FILE *f = fopen(path, "wb");
        fwrite(u, sizeof(double), n, f);
        fclose(f);
    }
    free(u);
    free(t);
}
int main(int argc, char **argv) {
    if (argc != 4) return 2;
    size_t n = strtoull(argv[2], NULL, 10);
    int reps = atoi(argv[3]);
    char path[4096];
    snprintf(path, sizeof path, "%s/fpd_points.bin", argv[1]);
    FILE *f = fopen(path, "rb");
    if (!f) return 1;
    double *all = malloc(2 * n * sizeof(double));
    if (fread(all, sizeof(double), 2 * n, f) != 2 * n) return 1;
    fclose(f);
    run(argv[1], "t1_fpd", t1_fpd_eval, t1_fpd_eval_batch, all, all + n, n, reps);
    run(argv[1], "it2_fpd_bmm", it2_fpd_bmm_eval, it2_fpd_bmm_eval_batch, all, all + n, n, reps);
    return 0;
}
C
FLAGS=(-O3 -march=native -std=c99)
gcc "${FLAGS[@]}" -c -o "$WORK/gen/t1_fpd.o" "$WORK/gen/t1_fpd.c"
gcc "${FLAGS[@]}" -c -o "$WORK/gen/it2_fpd_bmm.o" "$WORK/gen/it2_fpd_bmm.c"
gcc -O3 -march=native -o "$WORK/bin/harness" -I"$WORK/gen" "$WORK/gen/harness.c" "$WORK/gen/t1_fpd.o" "$WORK/gen/it2_fpd_bmm.o" -lm
gcc -O3 -march=native -o "$WORK/bin/plain_fpd" "$HERE/plain_fpd.c" -lm

{
  echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
  for round in $(seq "$ROUNDS"); do
    pin "$WORK/bin/harness" "$WORK" "$N_FPD" "$REPS"
    pin "$WORK/bin/plain_fpd" "$WORK" "$N_FPD" "$REPS"
  done
  echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$WORK/results.txt"

python3 - "$WORK" "$BENCHMARKS" "$N_FPD" "$ROUNDS" "${PIN_CPU:-none}" <<'PYEOF'
import collections, datetime, platform, re, statistics, struct, subprocess, sys
work, bench, n, rounds, pin = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5]
text = open(work + "/results.txt").read()
runs = collections.defaultdict(list)
for kind, system, mode, _, ns in re.findall(r"RESULT (\w+) (\w+) (\w+) (\d+) ([\d.]+)", text):
    runs[(kind, system, mode)].append(float(ns))
med = {k: statistics.median(v) for k, v in runs.items()}
def load(name):
    data = open(f"{work}/out/{name}.bin", "rb").read()
    return struct.unpack("<%dd" % (len(data) // 8), data)
checks = []
for system in ["t1_fpd", "it2_fpd_bmm"]:
    ref = load(f"c_{system}_batch")
    for mode in ["batch", "single"]:
        got = load(f"gen_{system}_{mode}")
        worst = max(abs(a - b) for a, b in zip(ref, got))
        checks.append(f"`{system} {mode}` {worst:.3g} {'ok' if worst <= 1e-12 else 'DIFFERS'}")
loads = re.findall(r"load (before|after): (.*)", text)
cpu = subprocess.run(["sh", "-c", "lscpu | sed -n 's/^Model name: *//p'"], capture_output=True, text=True).stdout.strip()
gcc = subprocess.run(["gcc", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
lines = [
    "<!-- codegen_fpd.sh: begin (benches/peers/codegen_fpd.sh writes this section) -->",
    "## Generated C beside the plain C loops on the FPD",
    "",
    f"Written by `benches/peers/codegen_fpd.sh` ({datetime.datetime.utcnow():%Y-%m-%d %H:%M} UTC): `fuzzy codegen --lang c` (f64) of",
    "`t1_fpd.fz` and `it2_fpd.fz` (its BMM(0.3)) and `plain_fpd.c`, all `-O3 -march=native`, on",
    f"{n} seeded points, {rounds} interleaved rounds; a figure is the median over the rounds of each run's",
    "median pass, thread CPU time. Batch: `NAME_eval_batch` over columns; one call at a time:",
    "`NAME_eval` per point from another translation unit (not inlined), against `plain_fpd`'s",
    "`single_restrict` (a non-inlined call per point).",
    "",
    f"- Machine: {cpu}, {subprocess.run(['nproc'], capture_output=True, text=True).stdout.strip()} cores; {platform.platform()}; {gcc}.",
    f"- Pinned to CPU {pin}. Load average before: {loads[0][1] if loads else '?'}; after: {loads[-1][1] if loads else '?'} (cores shared with other jobs).",
    "- Generated outputs against `plain_fpd` batch (largest absolute difference, tolerance 1e-12): " + "; ".join(checks) + ".",
    "",
    "| system | mode | generated ns/eval | plain C loop | plain C ns/eval | plain C / generated |",
    "|---|---|---|---|---|---|",
]
for system in ["t1_fpd", "it2_fpd_bmm"]:
    for mode, c_mode in [("batch", None), ("single", "single_restrict")]:
        g = med[("gen", system, mode)]
        if c_mode is None:
            c_mode = min(("batch", "batch_sr", "batch_restrict"), key=lambda m: med[("c", system, m)])
        c = med[("c", system, c_mode)]
        lines.append(f"| {system} | {mode} | {g:.1f} | `{c_mode}` | {c:.1f} | {c / g:.2f}x |")
lines += [
    "",
    "Goals of issue 14: generated batch at least as fast per point as the fastest plain C batch loop",
    "(plain C / generated >= 1x), one call at a time within 1.2x of the C loop's call (>= 0.83x).",
    "<!-- codegen_fpd.sh: end -->",
]
section = "\n".join(lines) + "\n"
doc = open(bench).read()
begin, end = "<!-- codegen_fpd.sh: begin", "<!-- codegen_fpd.sh: end -->\n"
if begin in doc:
    i = doc.index(begin); j = doc.index(end, i) + len(end)
    doc = doc[:i] + section + doc[j:]
else:
    doc = doc.rstrip("\n") + "\n\n" + section
open(bench, "w").write(doc)
print(section)
PYEOF
