#!/usr/bin/env bash
# One command for the root-isolation benchmark: qeplan native, qeplan wasm (Node), PARI/GP and
# SymPy on the same inputs in the same run, then a table of times and ratios against the targets
# (>= 20x faster than SymPy, at least as fast as PARI/GP's polrootsreal, wasm within 3x of
# native), also written to bench/out/roots-<date>.md.
#
#   bench/run.sh [case names...]        (default: every case of bench/inputs.json)
#
#   QEPLAN_BENCH_MIN_TIME=0.5   seconds of repeats per measurement (at least 5 runs each)
#   SKIP_WASM=1 / SKIP_SYMPY=1 / SKIP_PARI=1  leave a side out
#
# Exit status: 1 if any side gave a wrong answer (the log says which), 0 otherwise (a missed
# speed target is reported, not an error).
set -euo pipefail
cd "$(dirname "$0")/.."
# The Python anchors (sympy, z3) live in the virtual environment scripts/setup.sh makes.
[ -x .venv/bin/python3 ] && PATH="$PWD/.venv/bin:$PATH"
[ -d "$HOME/.cargo/bin" ] && case ":$PATH:" in *":$HOME/.cargo/bin:"*) ;; *) PATH="$HOME/.cargo/bin:$PATH" ;; esac
t0=$SECONDS
step() { printf '==> [%4ss] %s\n' "$((SECONDS - t0))" "$*" >&2; }
mkdir -p bench/out
out=bench/out
stamp=$(date +%Y-%m-%d)
status=0

# 1. Inputs (deterministic; committed, so normally present).
if [ ! -f bench/inputs.json ]; then
  step "python3 bench/gen_inputs.py"
  python3 bench/gen_inputs.py
fi

# 2. SymPy.
if [ "${SKIP_SYMPY:-0}" != 1 ] && ! python3 -c 'import sympy' 2>/dev/null; then
  step "sympy missing: bash scripts/setup.sh puts it into .venv"
  bash scripts/setup.sh
fi

# 2b. PARI/GP (Debian's pari-gp, installed by scripts/setup.sh with the other oracles).
if [ "${SKIP_PARI:-0}" != 1 ] && ! command -v gp >/dev/null; then
  step "gp missing: bash scripts/setup.sh installs pari-gp"
  bash scripts/setup.sh || true
fi

# 3. Builds: the bench binary (release profile, LTO) and the Node wasm package.
step "cargo bench --bench roots --no-run"
cargo bench --bench roots --no-run 2>&1 | grep -v '^\s*$' | tail -3 >&2

if [ "${SKIP_WASM:-0}" != 1 ]; then
  wb=""
  for cand in .tools/bin/wasm-bindgen "${XDG_CACHE_HOME:-$HOME/.cache}/wasm-bindgen-cli/$(awk '$0=="name = \"wasm-bindgen\"" {getline; gsub(/version = |"/, ""); print; exit}' Cargo.lock)/bin/wasm-bindgen"; do
    [ -x "$cand" ] && { wb=$cand; break; }
  done
  if [ -x scripts/build-wasm.sh ] && [ -x .tools/bin/wasm-bindgen ] && [ -x node_modules/.bin/wasm-opt ]; then
    step "scripts/build-wasm.sh --node"
    scripts/build-wasm.sh --node >&2
  elif [ -n "$wb" ]; then
    # The same steps as the --node part of scripts/build-wasm.sh, without touching www/pkg.
    step "cargo build --target wasm32-unknown-unknown --release --lib; wasm-bindgen --target nodejs"
    CARGO_PROFILE_RELEASE_OPT_LEVEL=s cargo build --target wasm32-unknown-unknown --release --lib 2>&1 | tail -1 >&2
    "$wb" --target nodejs --out-dir target/pkg-node target/wasm32-unknown-unknown/release/qeplan.wasm
    # the nodejs glue is CommonJS; the repository's package.json says "type": "module"
    echo '{"type": "commonjs"}' > target/pkg-node/package.json
    if [ -x node_modules/.bin/wasm-opt ]; then
      node_modules/.bin/wasm-opt -O target/pkg-node/qeplan_bg.wasm -o target/pkg-node/qeplan_bg.opt.wasm
      mv target/pkg-node/qeplan_bg.opt.wasm target/pkg-node/qeplan_bg.wasm
    else
      echo "run.sh: node_modules/.bin/wasm-opt is missing (npm ci): the wasm is not optimized" >&2
    fi
  else
    echo "run.sh: no wasm-bindgen CLI (run scripts/setup.sh); skipping the wasm side" >&2
    SKIP_WASM=1
  fi
fi

# 4. Run the sides one after another (not in parallel: they would disturb each other).
step "native: cargo bench --bench roots"
cargo bench --bench roots -- "$@" >"$out/native.jsonl" || { echo "!!! native bench failed or gave wrong answers" >&2; status=1; }
: >"$out/wasm.jsonl"
if [ "${SKIP_WASM:-0}" != 1 ]; then
  step "wasm: node bench/wasm_bench.mjs"
  node bench/wasm_bench.mjs "$@" >"$out/wasm.jsonl" || { echo "!!! wasm bench failed or gave wrong answers" >&2; status=1; }
fi
: >"$out/pari.jsonl"
if [ "${SKIP_PARI:-0}" != 1 ] && command -v gp >/dev/null; then
  only=$(IFS=,; echo "$*")
  step "PARI/GP: python3 bench/pari_bench.py (polrootsreal in one gp process)"
  python3 bench/pari_bench.py ${only:+--only "$only"} >"$out/pari.jsonl" || { echo "!!! PARI/GP gave unexpected root counts" >&2; status=1; }
fi
: >"$out/sympy.jsonl"
if [ "${SKIP_SYMPY:-0}" != 1 ]; then
  only=$(IFS=,; echo "$*")
  step "SymPy: python3 bench/sympy_bench.py"
  python3 bench/sympy_bench.py ${only:+--only "$only"} >"$out/sympy.jsonl" || { echo "!!! SymPy gave unexpected root counts" >&2; status=1; }
fi

# 5. The table.
step "report"
cpu=$(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2- | sed 's/^ *//' || true)
commit="$(git rev-parse --short HEAD 2>/dev/null || echo '?')$(git diff --quiet HEAD -- src 2>/dev/null || echo ' + uncommitted src changes')"
echo
python3 bench/report.py "$out/native.jsonl" "$out/wasm.jsonl" "$out/sympy.jsonl" "$out/pari.jsonl" \
  --md "$out/roots-$stamp.md" \
  --env "date=$(date -u +%Y-%m-%dT%H:%MZ)" --env "commit=$commit" \
  --env "cpu=${cpu:-unknown} ($(nproc) cores)" --env "rustc=$(rustc --version)" || status=1
echo
echo "written: $out/roots-$stamp.md (raw: $out/{native,wasm,sympy,pari}.jsonl); total $((SECONDS - t0)) s" >&2
exit $status
