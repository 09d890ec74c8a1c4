#!/usr/bin/env bash
# Installs the editor tests' pinned npm packages (tests/editors/package-lock.json) into tests/editors/node_modules.
# Idempotent: an install that matches the lock file is kept. The ctest tests editors.* fail without it.
set -euo pipefail
cd "$(dirname "$0")/../tests/editors"
command -v npm >/dev/null || { echo "fetch-node-tests: error: npm not found (scripts/setup.sh installs nodejs and npm)" >&2; exit 1; }
if [ -f node_modules/.package-lock.json ] && [ node_modules/.package-lock.json -nt package-lock.json ]; then
  echo "fetch-node-tests: tests/editors/node_modules is up to date"
  exit 0
fi
npm ci --no-audit --no-fund --silent
echo "fetch-node-tests: installed $(ls node_modules | wc -l) top-level packages in tests/editors/node_modules"
