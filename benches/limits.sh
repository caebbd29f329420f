#!/usr/bin/env bash
# Time and peak memory of graspwell at the caps the README lists under "Limits".
# Criterion measures time only; a cap is about memory as well, so this script runs the
# release binary under GNU time (`/usr/bin/time -v`) on generated inputs at each cap.
# Run by hand from the repository root (not part of CI):  bash benches/limits.sh
# It writes its inputs to a temporary directory and prints one line per case:
#   case, wall time (s), peak resident memory (MB), exit code.
set -euo pipefail
cargo build --release --quiet
bin=target/release/graspwell
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

python3 - "$tmp" <<'PY'
import math, sys
d = sys.argv[1]
# 10,000 explicit force directions (the cap): a fan in the x-z plane.
with open(f"{d}/directions.toml", "w") as f:
    for k in range(10_000):
        th = k * 2 * math.pi / 10_000
        f.write(f"[[direction]]\nforce = [{math.cos(th)!r}, 0.0, {math.sin(th)!r}]\n")
# A move of 10,000 waypoints (the cap).
with open(f"{d}/waypoints.toml", "w") as f:
    f.write("[move]\nmass = 0.2\nwaypoints = [\n")
    for k in range(10_000):
        t = k * 1e-3
        f.write(f"  {{ t = {t!r}, p = [{0.1*t + 0.01*math.sin(3*t)!r}, 0.0, {0.01*math.sin(2*t)!r}] }},\n")
    f.write("]\n")
PY

measure() {
    local name=$1
    shift
    local code=0
    /usr/bin/time -v -o "$tmp/time" "$@" >/dev/null 2>"$tmp/err" || code=$?
    local wall rss
    wall=$(grep 'Elapsed (wall clock)' "$tmp/time" | awk '{print $NF}')
    rss=$(grep 'Maximum resident set size' "$tmp/time" | awk '{printf "%.0f", $NF / 1024}')
    printf '%-58s %10s %8s MB  exit %s\n' "$name" "$wall" "$rss" "$code"
}

measure "optimize-squeeze, 10,000 directions" \
    $bin optimize-squeeze examples/paper_plan.toml --task "$tmp/directions.toml"
measure "optimize-squeeze, a move of 10,000 waypoints" \
    $bin optimize-squeeze examples/paper_plan.toml --task "$tmp/waypoints.toml"
for budget in 2000 20000; do
    measure "plan --budget $budget (paper task, 6 directions)" \
        $bin plan examples/paper_plan.toml --task examples/paper_task.toml --budget $budget
done
for steps in 1000 100000; do
    measure "sweep --steps $steps (paper_fig4, 1 direction)" \
        $bin sweep examples/paper_fig4.toml --param young_modulus --from 1.5e10 --to 5e10 --steps $steps
done
