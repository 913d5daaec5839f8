#!/usr/bin/env bash
# One command for the QE benchmark: qeplan native (method auto, choosing its own variable order),
# qeplan wasm (Node), QEPCAD B (given the variable order it does best with: the case's
# `qepcad-order` in the golden file) and Z3 (closed sentences only) on the golden cases
# (tests/golden/qe/*.qe: the classic QE problems of cad.qe, the paper's formulas) in the same
# run, then a table of times, CAD cells and ratios (qeplan/QEPCAD B, wasm/native, qeplan/Z3,
# with geometric means), also written to bench/out/qe-<date>.md. A case qeplan cannot answer
# shows its error in the report.
#
#   bench/qe/run.sh [case names...]      (default: every golden case)
#
#   QEPLAN_BENCH_MIN_TIME=0.5   seconds of repeats per measurement (at least 3 runs each)
#   QEPLAN_QEPCAD_TIMEOUT=30    seconds before a QEPCAD B run is cut (shown as "timeout"); the
#                               published comparison uses 120: QEPLAN_QEPCAD_TIMEOUT=120
#   QEPLAN_Z3_TIMEOUT=60        seconds per Z3 decision
#   QEPLAN_BENCH_BUDGET=2e9     qeplan's step budget per case
#   SKIP_WASM=1 / SKIP_QEPCAD=1 / SKIP_Z3=1 leave a side out
#   REUSE_WASM=1                use the wasm build in target/pkg-node as it is (no rebuild)
#
# Exit status: 1 if the native side's result disagrees with a golden expected result, 0 otherwise.
set -euo pipefail
cd "$(dirname "$0")/../.."
# The Python anchors (sympy, z3) live in the virtual environment scripts/setup.sh makes.
[ -x .venv/bin/python3 ] && PATH="$PWD/.venv/bin:$PATH"
t0=$SECONDS
step() { printf '==> [%4ss] %s\n' "$((SECONDS - t0))" "$*" >&2; }
out=bench/out
mkdir -p "$out"
stamp=$(date +%Y-%m-%d)
status=0

# 1. Builds: the bench binary (release profile, LTO) and the Node wasm package (as bench/run.sh).
step "cargo bench --bench qe --no-run"
cargo bench --bench qe --no-run 2>&1 | grep -v '^\s*$' | tail -3 >&2

if [ "${SKIP_WASM:-0}" != 1 ] && [ "${REUSE_WASM:-0}" = 1 ] && [ -f target/pkg-node/qeplan.js ]; then
  step "wasm: reusing target/pkg-node (REUSE_WASM=1)"
elif [ "${SKIP_WASM:-0}" != 1 ]; then
  # The wasm-bindgen CLI: the one scripts/setup.sh puts in .tools/bin, else one on PATH.
  wb=""
  if [ -x .tools/bin/wasm-bindgen ]; then wb=.tools/bin/wasm-bindgen; elif command -v wasm-bindgen >/dev/null; then wb=$(command -v wasm-bindgen); fi
  if [ -x scripts/build-wasm.sh ] && [ -x .tools/bin/wasm-bindgen ] && [ -x node_modules/.bin/wasm-opt ]; then
    step "scripts/build-wasm.sh --node"
    scripts/build-wasm.sh --node >&2
  elif [ -n "$wb" ]; then
    step "cargo build --target wasm32-unknown-unknown --release --lib; wasm-bindgen --target nodejs"
    CARGO_PROFILE_RELEASE_OPT_LEVEL=s cargo build --target wasm32-unknown-unknown --release --lib 2>&1 | tail -1 >&2
    "$wb" --target nodejs --out-dir target/pkg-node target/wasm32-unknown-unknown/release/qeplan.wasm
    echo '{"type": "commonjs"}' > target/pkg-node/package.json
    if [ -x node_modules/.bin/wasm-opt ]; then
      node_modules/.bin/wasm-opt -O target/pkg-node/qeplan_bg.wasm -o target/pkg-node/qeplan_bg.opt.wasm
      mv target/pkg-node/qeplan_bg.opt.wasm target/pkg-node/qeplan_bg.wasm
    else
      echo "qe/run.sh: node_modules/.bin/wasm-opt is missing (npm ci): the wasm is not optimized" >&2
    fi
  else
    echo "qe/run.sh: no wasm-bindgen CLI (run scripts/setup.sh); skipping the wasm side" >&2
    SKIP_WASM=1
  fi
fi

# 2. The three sides one after another (not in parallel: they would disturb each other).
qin="$out/qe-qepcad-inputs"
zin="$out/qe-smtlib-inputs"
rm -rf "$qin" "$zin"
export QEPLAN_QEPCAD_TIMEOUT=${QEPLAN_QEPCAD_TIMEOUT:-30}
step "native: cargo bench --bench qe"
cargo bench --bench qe -- --emit-qepcad "$qin" --emit-smtlib "$zin" "$@" >"$out/qe-native.jsonl" || { echo "!!! native QE bench failed or disagreed with a golden result" >&2; status=1; }
: >"$out/qe-wasm.jsonl"
if [ "${SKIP_WASM:-0}" != 1 ]; then
  step "wasm: node bench/qe/wasm_qe.mjs"
  node bench/qe/wasm_qe.mjs "$@" >"$out/qe-wasm.jsonl" || { echo "!!! wasm QE bench failed" >&2; status=1; }
fi
: >"$out/qe-qepcad.jsonl"
if [ "${SKIP_QEPCAD:-0}" != 1 ]; then
  if command -v qepcad >/dev/null; then
    step "QEPCAD B: bench/qe/qepcad_bench.py"
    python3 bench/qe/qepcad_bench.py "$qin" "$@" >"$out/qe-qepcad.jsonl" || { echo "!!! QEPCAD bench failed" >&2; status=1; }
  else
    echo "qe/run.sh: qepcad is not installed (scripts/setup.sh); skipping the QEPCAD side" >&2
  fi
fi
: >"$out/qe-z3.jsonl"
if [ "${SKIP_Z3:-0}" != 1 ]; then
  if python3 -c 'import z3' 2>/dev/null; then
    step "Z3: bench/qe/z3_bench.py"
    python3 bench/qe/z3_bench.py "$zin" "$@" >"$out/qe-z3.jsonl" || { echo "!!! Z3 bench failed" >&2; status=1; }
  else
    echo "qe/run.sh: the z3 module (PyPI z3-solver) is not installed (scripts/setup.sh); skipping the Z3 side" >&2
  fi
fi

# 3. The table.
step "report"
cpu=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//' || true)
commit="$(git rev-parse --short HEAD 2>/dev/null || echo '?')$(git diff --quiet HEAD -- src 2>/dev/null || echo ' + uncommitted src changes')"
echo
python3 bench/qe/report.py "$out/qe-native.jsonl" "$out/qe-wasm.jsonl" "$out/qe-qepcad.jsonl" "$out/qe-z3.jsonl" \
  --md "$out/qe-$stamp.md" --env "QEPCAD B timeout=${QEPLAN_QEPCAD_TIMEOUT} s (qepcad +N20000000), min time per measurement=${QEPLAN_BENCH_MIN_TIME:-0.5} s" \
  --env "date=$(date -u +%Y-%m-%dT%H:%MZ)" --env "commit=$commit" \
  --env "cpu=${cpu:-unknown} ($(nproc) cores)" --env "rustc=$(rustc --version)" \
  --env "node=$(node --version 2>/dev/null || echo none)" \
  --env "z3=$(python3 -c 'import z3; print(z3.get_version_string())' 2>/dev/null || echo none)" || status=1
echo
echo "written: $out/qe-$stamp.md (raw: $out/qe-{native,wasm,qepcad,z3}.jsonl); total $((SECONDS - t0)) s" >&2
exit $status
