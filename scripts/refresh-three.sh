#!/usr/bin/env bash
# Refreshes the vendored three.js of the HTML report (compiler/report/vendor/)
# from the npm registry: installs the pinned three and esbuild in a temporary
# folder, bundles what compiler/report/three-entry.js names (tree-shaken and
# minified, exposing the global THREE) and copies three's licence beside it.
# Change THREE_VERSION to move to another release; commit the result.
set -euo pipefail
THREE_VERSION=0.187.0
ESBUILD_VERSION=0.28.2
root="$(cd "$(dirname "$0")/.." && pwd)"
vendor="$root/compiler/report/vendor"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
npm init -y >/dev/null
npm install --no-audit --no-fund --silent "three@$THREE_VERSION" "esbuild@$ESBUILD_VERSION"
cp "$root/compiler/report/three-entry.js" .
npx esbuild three-entry.js --bundle --minify --format=iife --global-name=THREE --target=es2020 \
  --legal-comments=none --outfile=three-bundle.min.js
# The bundle is pasted inside <script>: it must not close the element.
if grep -qi '</script' three-bundle.min.js; then
  echo "refresh-three.sh: the bundle contains '</script'; it cannot be inlined" >&2
  exit 1
fi
mkdir -p "$vendor"
{
  echo "/* three.js $THREE_VERSION (MIT licence, see LICENSE beside this file), bundled by scripts/refresh-three.sh */"
  cat three-bundle.min.js
} >"$vendor/three-bundle.min.js"
cp node_modules/three/LICENSE "$vendor/LICENSE"
echo "$THREE_VERSION" >"$vendor/VERSION"
echo "refresh-three.sh: three $THREE_VERSION -> $vendor ($(wc -c <"$vendor/three-bundle.min.js") bytes)"
