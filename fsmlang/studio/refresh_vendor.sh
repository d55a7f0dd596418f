#!/usr/bin/env bash
# Refresh the studio's vendored JavaScript from the npm registry at the pinned versions, with licences.
#   static/vendor/graphviz/  @hpcc-js/wasm-graphviz: Graphviz compiled to WebAssembly (the wasm is
#                            embedded in the ES module), so drawing needs no network and no `dot`
#   static/vendor/uplot/     uPlot: the simulator's live metric plots
# Usage: bash fsmlang/studio/refresh_vendor.sh   (edit the versions below to move; commit the result)
set -euo pipefail
GRAPHVIZ_VERSION=1.29.2
UPLOT_VERSION=1.6.32
here="$(cd "$(dirname "$0")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

fetch() {  # fetch NAME VERSION -> $work/NAME-sanitised/package
  local dir="$work/$(echo "$1" | tr '/@' '__')"
  mkdir -p "$dir"
  (cd "$dir" && npm pack --silent "$1@$2" >/dev/null && tar xzf ./*.tgz)
  echo "$dir/package"
}

note() {  # note DEST NAME VERSION LICENCE FILE...
  local dest="$1" name="$2" version="$3" licence="$4"; shift 4
  { echo "$name $version from the npm registry; licence: $licence (see LICENSE)"
    for f in "$@"; do echo "sha256 $(sha256sum "$dest/$f" | cut -d' ' -f1)  $f"; done; } > "$dest/VERSION"
}

pkg="$(fetch @hpcc-js/wasm-graphviz "$GRAPHVIZ_VERSION")"
dest="$here/static/vendor/graphviz"
mkdir -p "$dest"
grep -v '^//# sourceMappingURL=' "$pkg/dist/index.js" > "$dest/graphviz.js"
cp "$pkg/LICENSE" "$dest/LICENSE"
note "$dest" @hpcc-js/wasm-graphviz "$GRAPHVIZ_VERSION" \
  "Apache-2.0; the Graphviz library compiled into it is under the Eclipse Public License 1.0" graphviz.js

pkg="$(fetch uplot "$UPLOT_VERSION")"
dest="$here/static/vendor/uplot"
mkdir -p "$dest"
rm -f "$dest/uPlot.esm.js"
cp "$pkg/dist/uPlot.iife.min.js" "$dest/uPlot.iife.min.js"  # a classic script: defines window.uPlot
cp "$pkg/dist/uPlot.min.css" "$dest/uPlot.min.css"
cp "$pkg/LICENSE" "$dest/LICENSE"
note "$dest" uplot "$UPLOT_VERSION" MIT uPlot.iife.min.js uPlot.min.css

echo "vendored @hpcc-js/wasm-graphviz $GRAPHVIZ_VERSION and uplot $UPLOT_VERSION"
