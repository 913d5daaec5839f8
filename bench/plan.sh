#!/usr/bin/env bash
# The planning benchmark: bench/plan.rs (native, `cargo bench --bench plan`) and
# bench/plan_wasm.mjs (Node wasm) on the paper's examples and the generated zigzag scenes, then a
# table with the targets marked met / not met; also written to bench/out/plan-<date>.md.
#
#   bench/plan.sh [name substrings...]     QEPLAN_BENCH_MIN_TIME=0.5   SKIP_WASM=1
#
# Targets: < 50 us per segment-obstacle check for degree-2 obstacles natively; the paper's
# 3-segment example (worked-example) < 5 ms in wasm; cost linear in the number of segments
# (plan time per segment at 1000 waypoints within 1.5x of that at 10).
# Exit status 1 if a scene gave a wrong answer (not feasible), 0 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
# The Python anchors (sympy, z3) live in the virtual environment scripts/setup.sh makes.
[ -x .venv/bin/python3 ] && PATH="$PWD/.venv/bin:$PATH"
[ -d "$HOME/.cargo/bin" ] && case ":$PATH:" in *":$HOME/.cargo/bin:"*) ;; *) PATH="$HOME/.cargo/bin:$PATH" ;; esac
mkdir -p bench/out
out=bench/out; stamp=$(date +%Y-%m-%d); status=0
[ -f bench/scenes/zigzag-10-deg2.json ] || python3 bench/gen_scenes.py
echo "==> cargo bench --bench plan" >&2
cargo bench --bench plan -- "$@" > "$out/plan-native.jsonl" || status=1
: > "$out/plan-wasm.jsonl"
if [ "${SKIP_WASM:-0}" != 1 ]; then
  [ -f target/pkg-node/qeplan.js ] || bash scripts/build-wasm.sh --node >&2
  echo "==> node bench/plan_wasm.mjs" >&2
  node bench/plan_wasm.mjs "$@" > "$out/plan-wasm.jsonl" || status=1
fi
python3 - "$out/plan-native.jsonl" "$out/plan-wasm.jsonl" "$out/plan-$stamp.md" <<'PY'
import json, sys, subprocess
nat = {}; wasm = {}
for path, d in ((sys.argv[1], nat), (sys.argv[2], wasm)):
    for line in open(path):
        r = json.loads(line)
        if "name" in r: d[r["name"]] = r
f = lambda x, p=3: "—" if x is None else (f"{x:.{p}f}" if x < 100 else f"{x:,.0f}".replace(",", " "))
rows = ["| scene | segments | obstacles | feasible | native ms | native µs/seg·obs | check µs/seg·obs | wasm ms | wasm µs/seg·obs | W/N |",
        "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|"]
for name, n in nat.items():
    w = wasm.get(name, {})
    ratio = w["ms"] / n["ms"] if w.get("ms") else None
    rows.append(f"| {name} | {n['segments']} | {n['obstacles']} | {str(n['feasible']).lower()} | {f(n['ms'])} | {f(n['us_per_segment_obstacle'],1)} | "
                f"{f(n['check_us_per_segment_obstacle'],1)} | {f(w.get('ms'))} | {f(w.get('us_per_segment_obstacle'),1)} | {'—' if ratio is None else f'{ratio:.1f}×'} |")
mark = lambda ok: "n/a" if ok is None else ("**met**" if ok else "**not met**")
tg = []
d2 = [n for k, n in nat.items() if k.startswith("zigzag") and k.endswith("deg2")]
if d2:
    worst_plan = max(n["us_per_segment_obstacle"] for n in d2)
    worst_check = max(n["check_us_per_segment_obstacle"] for n in d2)
    tg.append(f"- < 50 µs per segment-obstacle check, degree 2, native: whole plan / (seg·obs) worst {worst_plan:.1f} µs → {mark(worst_plan < 50)}; "
              f"decision alone (`path_failure`) worst {worst_check:.1f} µs → {mark(worst_check < 50)}")
we = wasm.get("worked-example")
tg.append(f"- paper's 3-segment example (worked-example) < 5 ms in wasm: {f(we['ms']) + ' ms' if we else 'not run'} → {mark(we['ms'] < 5 if we else None)}")
for d in (2, 4):
    a, b = nat.get(f"zigzag-10-deg{d}"), nat.get(f"zigzag-1000-deg{d}")
    if a and b:
        pa, pb = a["ms"] / a["segments"], b["ms"] / b["segments"]
        tg.append(f"- linear in segments, degree {d}: {pa:.2f} ms/segment at 11 segments, {pb:.2f} at 1001 (×{pb/pa:.2f}) → {mark(pb / pa <= 1.5)}")
text = "# bench/plan\n\n" + "\n".join(rows) + "\n\n" + "\n".join(tg) + "\n\n" \
    "native µs/seg·obs = whole `api::plan` / (segments × obstacles), including the certificate; check = `motion::plan::path_failure` alone on ≤ 10 planned segments.\n"
print(text)
open(sys.argv[3], "w").write(text)
PY
echo "written: $out/plan-$stamp.md" >&2
exit $status
