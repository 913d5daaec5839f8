#!/usr/bin/env bash
# Budget benchmark (bench/README.md): time to the budget error and peak memory per input family
# and budget, natively, in one run. QUICK=1 leaves out the 50M budgets; --only=FAMILY,... runs
# just those families.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet
exec python3 bench/budget/driver.py target/release/qeplan ${QUICK:+--quick} "$@"
