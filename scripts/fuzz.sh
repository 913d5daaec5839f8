#!/usr/bin/env bash
# A longer fuzzing run of one cargo-fuzz target (README, "Fuzzing"):
#   bash scripts/fuzz.sh TARGET [SECONDS]       TARGET: qe, plan, verify, parse_formula, parse_poly
# Writes the seed corpus (tests/fuzz_smoke.rs's seeds) into fuzz/corpus/TARGET, then runs libFuzzer
# with ASAN on nightly (SANITIZER=none for stable) and debug assertions, one process per input
# batch (-fork=1) so that a crash or timeout is recorded in fuzz/artifacts/TARGET and the run goes
# on. Needs `cargo install cargo-fuzz` (not part of scripts/setup.sh: CI does not fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:?usage: bash scripts/fuzz.sh TARGET [SECONDS]}
secs=${2:-600}
[ -d "$HOME/.cargo/bin" ] && case ":$PATH:" in *":$HOME/.cargo/bin:"*) ;; *) PATH="$HOME/.cargo/bin:$PATH" ;; esac
cargo fuzz --version >/dev/null 2>&1 || { echo "fuzz: cargo-fuzz is missing: cargo install cargo-fuzz" >&2; exit 1; }
case $target in
  qe | plan | verify) QEPLAN_FUZZ_CASES=0 QEPLAN_FUZZ_CORPUS=fuzz/corpus cargo test -q --test fuzz_smoke "${target}_seeds" >/dev/null ;;
  *) mkdir -p "fuzz/corpus/$target" ;;
esac
if [ "${SANITIZER:-address}" = none ] || ! rustup toolchain list | grep -q '^nightly'; then
  set -- cargo fuzz run --sanitizer none
else
  set -- cargo +nightly fuzz run
fi
mkdir -p "fuzz/artifacts/$target"
exec "$@" -O -a "$target" "fuzz/corpus/$target" -- -max_total_time="$secs" -timeout=60 -rss_limit_mb=2048 \
  -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -print_final_stats=1
