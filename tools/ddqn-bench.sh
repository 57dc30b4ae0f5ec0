#!/usr/bin/env bash
# DDQN training steps/s and batch-1 action selection, candle (bridge/benches/ddqn.rs) against PyTorch CPU
# (tools/ddqn_torch_bench.py), one thread each, side by side, ROUNDS (default 3) rounds alternating; prints each line
# and the ratios of the medians. PyTorch from PyPI goes into target/torch-venv (never into the repo).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x target/torch-venv/bin/python3 ]; then
    python3 -m venv target/torch-venv
    target/torch-venv/bin/python3 -m pip install -q torch numpy
fi
cargo build -q --release -p tether-bridge --bench ddqn
bench=$(ls -t target/release/deps/ddqn-* | grep -v '\.d$' | head -1)
out=$(mktemp)
for _ in $(seq "${ROUNDS:-3}"); do
    RAYON_NUM_THREADS=1 "$bench" --bench | tee -a "$out"
    OMP_NUM_THREADS=1 target/torch-venv/bin/python3 tools/ddqn_torch_bench.py | tee -a "$out"
done
python3 - "$out" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")]
c = [r for r in rows if r["impl"] == "candle"]
t = [r for r in rows if r["impl"] != "candle"]
med = lambda rs, k: statistics.median(r[k] for r in rs)
print(f"median training steps/s: candle {med(c, 'train_steps_per_s'):.0f}, {t[0]['impl']} {med(t, 'train_steps_per_s'):.0f}: "
      f"{med(c, 'train_steps_per_s') / med(t, 'train_steps_per_s'):.2f}x")
print(f"median batch-1 select: candle {med(c, 'select_us'):.2f} us, {t[0]['impl']} {med(t, 'select_us'):.2f} us: "
      f"{med(t, 'select_us') / med(c, 'select_us'):.2f}x")
PY
rm -f "$out"
