#!/usr/bin/env bash
# The performance benchmark (issue 5): full RK4 steps (all terms and the energy budget) of the
# 3D paper case at N = 22 and N = 33 and the 2D case at N = 50, at 1..nproc threads, after a
# warm-up. Writes bench/results/<date>_<host>.jsonl (one JSON object per case and thread count,
# first line the machine) and prints a table. Not a test: timings on shared machines are noisy.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${SLOSHSPH_BIN:-./build/sloshsph} # SLOSHSPH_BIN: another build to time (A against B)
[ -x "$bin" ] || { echo "build first: bash tools/bootstrap.sh" >&2; exit 1; }
out="bench/results/$(date -u +%Y-%m-%dT%H%M)_$(hostname -s).jsonl"
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
mem=$(awk '/MemTotal/ {printf "%.1f GiB", $2/1048576}' /proc/meminfo)
echo "{\"machine\": \"$cpu\", \"cores\": $(nproc), \"memory\": \"$mem\", \"commit\": \"$(git rev-parse --short HEAD 2>/dev/null || echo unknown)\", \"binary\": \"$("$bin" --version 2>/dev/null | head -1)\"}" > "$out"
run() { # case steps
  for t in $(seq 1 "$(nproc)"); do
    echo "bench: $1, $t thread(s), $2 steps" >&2
    "$bin" bench "$1" --threads "$t" --warmup 2 --steps "$2" >> "$out"
  done
}
run cases/paper/oil_3d_N22.toml "${STEPS_3D22:-10}"
run cases/paper/oil_3d_N33.toml "${STEPS_3D33:-4}"
run cases/paper/oil_2d_N50.toml "${STEPS_2D50:-20}"
/usr/bin/python3 - "$out" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print(rows[0])
print(f"{'case':<14}{'thr':>4}{'particles':>10}{'p-steps/s':>12}{'per core':>10}{'pairs/s':>10}{'B/particle':>11}  isa  shares")
for r in rows[1:]:
    sh = ' '.join(f"{k[:5]}={v:.2f}" for k, v in r['stage_share'].items() if v > 0.005)
    print(f"{r['case']:<14}{r['threads']:>4}{r['particles']:>10}{r['particle_steps_per_s']:>12.0f}"
          f"{r['particle_steps_per_core_s']:>10.0f}{r['pair_interactions_per_s']:>10.3g}"
          f"{r['peak_rss_bytes_per_particle']:>11.0f}  {r.get('instruction_set', '?')}  {sh}")
PY
echo "results: $out"
