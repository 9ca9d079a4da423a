#!/usr/bin/env bash
# Builds the static page into web/dist: the library compiled to WebAssembly by Debian's web
# toolchain (rustc-web, cargo-web, rust-web-src, lld), bound by wasm-bindgen-cli of the version
# the crate's lock file holds, uPlot from npm, the shipped vehicles and the EPA list's electric
# fleet imported by the CLI. Installs what it needs and is missing; run it as root on a fresh
# machine (apt-get), or with the packages already installed.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
dist=web/dist
tools=$root/target/web-tools

need_deb=()
for pair in rustc-web:/usr/bin/rustc cargo-web:/usr/bin/cargo rust-web-src:/usr/lib/rustlib/src/rust/library lld:/usr/bin/wasm-ld; do
  [ -e "${pair#*:}" ] || need_deb+=("${pair%%:*}")
done
if [ ${#need_deb[@]} -gt 0 ]; then
  echo "installing ${need_deb[*]} (Debian's web toolchain)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -q "${need_deb[@]}" >/dev/null ||
    { apt-get update -q >/dev/null && apt-get install -y -q "${need_deb[@]}" >/dev/null; }
fi

# wasm-bindgen-cli must be the version of the wasm-bindgen crate the lock file holds.
wbg_version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if ! "$tools/bin/wasm-bindgen" --version 2>/dev/null | grep -qx "wasm-bindgen $wbg_version"; then
  echo "installing wasm-bindgen-cli $wbg_version"
  # Without its TLS features: only its test runner's downloads use them, and they take the most
  # of its build.
  cargo install --quiet wasm-bindgen-cli --version "$wbg_version" --no-default-features --root "$tools"
fi

# The CLI (the host's toolchain) imports the EPA list's electric cars for the picker: the one
# EVSIM_BIN names, or a release build.
if [ -z "${EVSIM_BIN:-}" ]; then
  cargo build --quiet --release -p evsim-cli
  EVSIM_BIN=$root/target/release/evsim
fi

echo "building crates/evsim-web for wasm32-unknown-unknown"
RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 \
  CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_LINKER=wasm-ld \
  /usr/bin/cargo build --quiet --locked -p evsim-web --profile wasm \
  --target wasm32-unknown-unknown -Zbuild-std=std,panic_abort --ignore-rust-version

rm -rf "$dist.tmp"
mkdir -p "$dist.tmp/vendor" "$dist.tmp/vehicles"
"$tools/bin/wasm-bindgen" --target web --no-typescript --out-dir "$dist.tmp/pkg" \
  target/wasm32-unknown-unknown/wasm/evsim_web.wasm

(cd web && npm ci --silent --no-audit --no-fund)
cp web/node_modules/uplot/dist/uPlot.esm.js web/node_modules/uplot/dist/uPlot.min.css "$dist.tmp/vendor/"
cp web/node_modules/uplot/LICENSE "$dist.tmp/vendor/uPlot.LICENSE"
cp web/src/* "$dist.tmp/"

# The shipped vehicles, and their names for the picker.
python3 - "$dist.tmp/vehicles" vehicles/*.toml <<'PY'
import json, pathlib, shutil, sys, tomllib
out = pathlib.Path(sys.argv[1])
index = []
for f in sorted(sys.argv[2:]):
    p = pathlib.Path(f)
    shutil.copy(p, out / p.name)
    index.append({"file": p.name, "name": tomllib.loads(p.read_text())["name"]})
(out / "index.json").write_text(json.dumps(index, indent=1) + "\n")
PY
"$EVSIM_BIN" import epa-test-car-list data/epa/22-tstcar-bev.csv --out "$dist.tmp/fleet" -q

rm -rf "$dist"
mv "$dist.tmp" "$dist"
echo "built $dist ($(du -k "$dist/pkg/evsim_web_bg.wasm" | cut -f1) KiB of WebAssembly); open it with: cargo run --release -- serve $dist"
