#!/usr/bin/env bash
# Builds the viewer lab as a static web page in web/dist/ (index.html, dorsal-web.js, dorsal-web_bg.wasm), which
# any static server serves, e.g. `python3 -m http.server -d web/dist 8000`, then open http://127.0.0.1:8000.
#
# Steps: the wasm32 target (rustup), the wasm-bindgen CLI at exactly the version in Cargo.lock (cargo install
# --locked, once), the page's program built with the `web` profile (the size pass: opt-level "z", whole-program
# LTO, one codegen unit, stripped), and the JavaScript bindings.
set -euo pipefail
cd "$(dirname "$0")/.."

rustup target add wasm32-unknown-unknown
version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if ! wasm-bindgen --version 2>/dev/null | grep -qx "wasm-bindgen $version"; then
  # A registry mirror may lack one of the CLI's locked dependencies: then the newest compatible ones (the CLI itself
  # stays at the exact version, which is what must match the library).
  cargo install --locked --force wasm-bindgen-cli --version "$version" ||
    { echo "web/build.sh: --locked failed; installing wasm-bindgen-cli $version with resolved dependencies" >&2;
      cargo install --force wasm-bindgen-cli --version "$version"; }
fi
cargo build --profile web --target wasm32-unknown-unknown --no-default-features --features web --bin dorsal-web
# Where cargo put it: its target directory, which CARGO_TARGET_DIR or build.target-dir may move from target/.
target_dir=$(cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')
rm -rf web/dist
mkdir -p web/dist
wasm-bindgen --target web --no-typescript --out-dir web/dist \
  "${target_dir:?web/build.sh: cargo metadata names no target directory}/wasm32-unknown-unknown/web/dorsal-web.wasm"
cp web/index.html web/dist/
echo "web/dist: $(du -b web/dist/dorsal-web_bg.wasm | cut -f1) bytes of wasm"
