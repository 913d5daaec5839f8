#!/usr/bin/env bash
# One command for the QE benchmark: qeplan native, qeplan wasm (Node) and QEPCAD B on the golden
# cases (tests/golden/qe/*.qe, including the paper's segment formulas and formula (9)) in the same
# run, then a table of times and ratios (QEPCAD/qeplan, wasm/native), also written to
# bench/out/qe-<date>.md.
#
#   bench/qe/run.sh [case names...]      (default: every golden case)
#
#   QEPLAN_BENCH_MIN_TIME=0.5   seconds of repeats per measurement (at least 3 runs each)
#   QEPLAN_QEPCAD_TIMEOUT=60    seconds before a QEPCAD B run is cut (shown as "timeout")
#   SKIP_WASM=1 / SKIP_QEPCAD=1 leave a side out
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

if [ "${SKIP_WASM:-0}" != 1 ]; then
  # The wasm-bindgen CLI: the one scripts/setup.sh puts in .tools/bin, else one on PATH.
  wb=""
  if [ -x .tools/bin/wasm-bindgen ]; then wb=.tools/bin/wasm-bindgen; elif command -v wasm-bindgen >/dev/null; then wb=$(command -v wasm-bindgen); fi
  if [ -x scripts/build-wasm.sh ] && [ -x .tools/bin/wasm-bindgen ] && [ -x node_modules/.bin/wasm-opt ]; then
    step "scripts/build-wasm.sh --node"
    scripts/build-wasm.sh --node >&2
  elif [ -n "$wb" ]; then
    step "cargo build --target wasm32-unknown-unknown --release --lib; wasm-bindgen --target nodejs"
    cargo build --target wasm32-unknown-unknown --release --lib 2>&1 | tail -1 >&2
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
rm -rf "$qin"
step "native: cargo bench --bench qe"
cargo bench --bench qe -- --emit-qepcad "$qin" "$@" >"$out/qe-native.jsonl" || { echo "!!! native QE bench failed or disagreed with a golden result" >&2; status=1; }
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

# 3. The table.
step "report"
cpu=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//' || true)
commit="$(git rev-parse --short HEAD 2>/dev/null || echo '?')$(git diff --quiet HEAD -- src 2>/dev/null || echo ' + uncommitted src changes')"
echo
python3 bench/qe/report.py "$out/qe-native.jsonl" "$out/qe-wasm.jsonl" "$out/qe-qepcad.jsonl" \
  --md "$out/qe-$stamp.md" \
  --env "date=$(date -u +%Y-%m-%dT%H:%MZ)" --env "commit=$commit" \
  --env "cpu=${cpu:-unknown} ($(nproc) cores)" --env "rustc=$(rustc --version)" \
  --env "node=$(node --version 2>/dev/null || echo none)" || status=1
echo
echo "written: $out/qe-$stamp.md (raw: $out/qe-{native,wasm,qepcad}.jsonl); total $((SECONDS - t0)) s" >&2
exit $status
