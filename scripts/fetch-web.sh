#!/usr/bin/env bash
# Installs the viewer's pinned npm packages (web/package.json + web/package-lock.json: three, bundled into vepro at
# build time; puppeteer-core, which drives Debian's chromium in the browser test; gcode-parser, which reads the GRBL test's G-code) into build/web/node_modules.
# Usage: scripts/fetch-web.sh [DIR]   (default build/web; idempotent: kept while the lock file is unchanged)
# CMake reads three from DIR (cache variable VEPRO_WEB_DIR) and stops with a message naming this script when it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
dest=${1:-build/web}
command -v npm >/dev/null || { echo "fetch-web: error: npm not found (scripts/setup.sh installs nodejs and npm)" >&2; exit 1; }
mkdir -p "$dest"
if [ -f "$dest/.complete" ] && cmp -s web/package-lock.json "$dest/package-lock.json"; then
  echo "fetch-web: up to date in $dest"
  exit 0
fi
rm -f "$dest/.complete"
cp web/package.json web/package-lock.json "$dest/"
echo "fetch-web: npm ci in $dest"
(cd "$dest" && npm ci --ignore-scripts --no-audit --no-fund --silent)
touch "$dest/.complete"
echo "fetch-web: $(ls "$dest/node_modules" | wc -l) packages in $dest/node_modules"
