#!/usr/bin/env bash
# Build the page's wasm module into www/pkg (wasm-bindgen --target web, then wasm-opt -O).
#   --node   also write a --target nodejs build into target/pkg-node/ (for bench/ scripts)
# Needs the tools from scripts/setup.sh (.tools/bin/wasm-bindgen, node_modules/.bin/wasm-opt).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -d "$HOME/.cargo/bin" ] && case ":$PATH:" in *":$HOME/.cargo/bin:"*) ;; *) PATH="$HOME/.cargo/bin:$PATH" ;; esac
node_too=0
for arg in "$@"; do
  case "$arg" in
    --node) node_too=1 ;;
    *) echo "usage: $0 [--node]" >&2; exit 2 ;;
  esac
done
for tool in .tools/bin/wasm-bindgen node_modules/.bin/wasm-opt; do
  [ -x "$tool" ] || { echo "build-wasm: $tool is missing: run scripts/setup.sh first" >&2; exit 1; }
done
t0=$SECONDS
step() { printf '==> [%4ss] %s\n' "$((SECONDS - t0))" "$*"; }
size() { wc -c <"$1" | tr -d ' '; }

# The module is built for size (opt-level "s"): the page's budget is 700 KB gzipped, and at
# opt-level 3 it was 802 KB (613 KB at "s"), for 10-25 % more time per call (measured on CAD and
# curved plans; still within 3x of native). The native release profile keeps opt-level 3; the
# wasm target's artifacts live apart, so this does not rebuild native code. scripts/test.sh's
# wasm-node suite and the bench scripts set the same, so they share this build.
export CARGO_PROFILE_RELEASE_OPT_LEVEL=s
step "cargo build --target wasm32-unknown-unknown --release --lib (opt-level s)"
cargo build --target wasm32-unknown-unknown --release --lib
# Cargo writes where CARGO_TARGET_DIR says when it is set (a shared build directory).
raw="${CARGO_TARGET_DIR:-target}/wasm32-unknown-unknown/release/qeplan.wasm"

step "wasm-bindgen --target web --out-dir www/pkg"
.tools/bin/wasm-bindgen --target web --out-dir www/pkg "$raw"
bound=$(size www/pkg/qeplan_bg.wasm)

step "wasm-opt -O www/pkg/qeplan_bg.wasm"
# Write to a temporary file and move it into place, so an interrupted run never leaves a
# half-written module behind.
tmp=$(mktemp www/pkg/.qeplan_bg.XXXXXX.wasm)
trap 'rm -f "$tmp"' EXIT
node_modules/.bin/wasm-opt -O www/pkg/qeplan_bg.wasm -o "$tmp"
chmod 644 "$tmp"
mv "$tmp" www/pkg/qeplan_bg.wasm
trap - EXIT

if [ "$node_too" = 1 ]; then
  step "wasm-bindgen --target nodejs --out-dir target/pkg-node"
  .tools/bin/wasm-bindgen --target nodejs --out-dir target/pkg-node "$raw"
  # The glue is CommonJS; this stops the repository's "type": "module" from applying to it.
  echo '{ "type": "commonjs" }' >target/pkg-node/package.json
  tmp=$(mktemp target/pkg-node/.qeplan_bg.XXXXXX.wasm)
  node_modules/.bin/wasm-opt -O target/pkg-node/qeplan_bg.wasm -o "$tmp"
  chmod 644 "$tmp"
  mv "$tmp" target/pkg-node/qeplan_bg.wasm
fi

opt=$(size www/pkg/qeplan_bg.wasm)
gz=$(gzip -9c www/pkg/qeplan_bg.wasm | wc -c | tr -d ' ')
step "www/pkg/qeplan_bg.wasm: raw $(size "$raw") B, after wasm-bindgen $bound B, after wasm-opt $opt B ($gz B gzip -9)"
