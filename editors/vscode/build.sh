#!/bin/sh
# Build the FSP extension into fsmlang-fsp.vsix (from a clean clone: sh editors/vscode/build.sh).
# Needs Node.js 20+ and npm; takes the pinned packages of package-lock.json from the npm registry.
set -eu
cd "$(dirname "$0")"
mkdir -p syntaxes
cp ../fsp.tmLanguage.json syntaxes/fsp.tmLanguage.json  # the one grammar, shared with other editors
npm ci --no-audit --no-fund --loglevel=error
npx --no-install vsce package --out fsmlang-fsp.vsix
