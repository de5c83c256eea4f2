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
# MPI rows (issue 53): nproc ranks x 1 thread, to set against 1 rank x nproc threads; 30 steps so
# that a rebalance (every 25 steps) and a list rebuild are timed too.
if command -v mpirun > /dev/null && [ "$(nproc)" -gt 1 ]; then
  echo "bench: oil_3d_N33, $(nproc) ranks x 1 thread, ${STEPS_MPI:-30} steps (and 1 rank x $(nproc) threads)" >&2
  "$bin" bench cases/paper/oil_3d_N33.toml --threads "$(nproc)" --warmup 2 --steps "${STEPS_MPI:-30}" >> "$out"
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np "$(nproc)" --bind-to core \
    "$bin" bench cases/paper/oil_3d_N33.toml --threads 1 --warmup 2 --steps "${STEPS_MPI:-30}" >> "$out"
fi
/usr/bin/python3 - "$out" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
print(rows[0])
print(f"{'case':<14}{'rnk':>4}{'thr':>4}{'particles':>10}{'p-steps/s':>12}{'per core':>10}{'pairs/s':>10}{'B/particle':>11}  isa  shares")
for r in rows[1:]:
    sh = ' '.join(f"{k[:5]}={v:.2f}" for k, v in r['stage_share'].items() if v > 0.005)
    print(f"{r['case']:<14}{r.get('ranks', 1):>4}{r['threads']:>4}{r['particles']:>10}{r['particle_steps_per_s']:>12.0f}"
          f"{r['particle_steps_per_core_s']:>10.0f}{r['pair_interactions_per_s']:>10.3g}"
          f"{r['peak_rss_bytes_per_particle']:>11.0f}  {r.get('instruction_set', '?')}  {sh}"
          + (f"  halo={r['halo_particles']:.0f} exchange={r['exchange_share']:.3f}" if r.get('ranks', 1) > 1 else ""))
PY
echo "results: $out"
