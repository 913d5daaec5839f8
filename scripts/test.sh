#!/usr/bin/env bash
# Runs every test (this is what CI runs, through .ci/run):
#   1. native    cargo test --no-fail-fast          unit, integration and doc tests (dev profile:
#                debug assertions on, dependencies optimised; see Cargo.toml), among them the
#                fuzz smoke (tests/fuzz_smoke.rs: the cargo-fuzz targets' bodies on their seeds
#                and 2500 deterministic mutations each, about a minute, no cargo-fuzz needed)
#                and the oracle tests against QEPCAD B and z3 (installed by scripts/setup.sh)
#   2. num       cargo test --features num --lib --test num_conv   the num-rational / num-bigint conversions
#   3. wasm-node cargo test --target wasm32-unknown-unknown --release --test wasm_node   the wasm boundary in Node
#   4. js        node --test tests/js/              the page's pure JS modules
#   5. wasm-build  scripts/build-wasm.sh            the page's module (wasm-bindgen + wasm-opt)
#   6. e2e       node tests/e2e/smoke.mjs           the page in headless Chromium
# Every suite runs even when an earlier one failed (except e2e, which needs a fresh build); logs
# go to target/test-logs/. The last line is "suites: N passed, N failed"; the exit code is
# non-zero when anything failed.
set -uo pipefail
cd "$(dirname "$0")/.."
[ -d "$HOME/.cargo/bin" ] && case ":$PATH:" in *":$HOME/.cargo/bin:"*) ;; *) PATH="$HOME/.cargo/bin:$PATH" ;; esac
export CARGO_TERM_PROGRESS_WHEN=never
t0=$SECONDS
stamp() { printf '[%4ss]' "$((SECONDS - t0))"; }

if ! bash scripts/setup.sh </dev/null; then
  echo "$(stamp) setup failed: no suite was run"
  echo "suites: 0 passed, 1 failed"
  exit 1
fi

# The Python oracles live in the repository's virtual environment (scripts/setup.sh); put it first
# so that every python3 the suites start (tests, the e2e page server) is that one.
[ -x .venv/bin/python3 ] && PATH="$PWD/.venv/bin:$PATH"
export PATH

logs=target/test-logs
mkdir -p "$logs"
passed=0
failed=0
report=()

# suite NAME TIMEOUT_SECONDS COMMAND...
suite() {
  local name=$1 limit=$2 start=$SECONDS rc
  shift 2
  echo
  echo "==> $(stamp) suite $name: $*"
  timeout --kill-after=30 "$limit" "$@" </dev/null 2>&1 | tee "$logs/$name.log"
  rc=${PIPESTATUS[0]}
  [ "$rc" = 124 ] && echo "!! suite $name timed out after ${limit}s"
  if [ "$rc" = 0 ]; then
    passed=$((passed + 1))
    report+=("$(printf '  %-10s ok     %5ss' "$name" "$((SECONDS - start))")")
  else
    failed=$((failed + 1))
    report+=("$(printf '  %-10s FAILED %5ss (exit %s, log %s)' "$name" "$((SECONDS - start))" "$rc" "$logs/$name.log")")
  fi
  return "$rc"
}

suite native 3000 cargo test --no-fail-fast
suite num 1200 cargo test --features num --lib --test num_conv
# Release, not dev: the dev profile's debug info makes a ~30 MB test module that takes minutes to
# build on 2 cores. The release build takes about a minute and is the very build of qeplan.wasm
# that scripts/build-wasm.sh uses below (Cargo.toml aligns the features so that they match).
suite wasm-node 1200 env CARGO_PROFILE_RELEASE_OPT_LEVEL=s cargo test --target wasm32-unknown-unknown --release --test wasm_node
suite js 120 node --test tests/js/
if suite wasm-build 1200 bash scripts/build-wasm.sh; then
  suite e2e 200 node tests/e2e/smoke.mjs
else
  failed=$((failed + 1))
  report+=("$(printf '  %-10s FAILED (not run: the wasm build failed)' e2e)")
fi

echo
echo "==> $(stamp) summary"
printf '%s\n' "${report[@]}"
echo "suites: $passed passed, $failed failed"
[ "$failed" = 0 ]
