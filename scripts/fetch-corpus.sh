#!/usr/bin/env bash
# Fetches the public drawings the tests and benchmarks use (pinned npm icon packages) into build/corpus/<package>/.
# Usage: scripts/fetch-corpus.sh [DIR]   (default build/corpus; idempotent: a package already unpacked is kept)
# The packages are test data only: nothing from them is compiled in or committed. Their licences travel with them
# (each unpacked folder keeps its LICENSE file); docs/design/cases.md lists them.
set -euo pipefail
cd "$(dirname "$0")/.."
dest=${1:-build/corpus}
packages=(
  "@tabler/icons@3.57.0"               # MIT, outline (stroke) and filled icons, 24 x 24
  "bootstrap-icons@1.13.2"             # MIT, filled, evenodd holes, 16 x 16
  "@mdi/svg@7.4.47"                    # Apache-2.0, filled paths, 24 x 24
  "feather-icons@4.29.2"               # MIT, stroke only: circles, lines, polylines
  "heroicons@2.2.0"                    # MIT, outline and solid, evenodd
  "@fortawesome/fontawesome-free@7.3.1" # CC BY 4.0 (icons), filled, large viewBoxes
  "simple-icons@16.37.0"               # CC0-1.0, brand logos, dense filled paths
  "@primer/octicons@19.42.0"           # MIT, filled
)
command -v npm >/dev/null || { echo "fetch-corpus: error: npm not found (scripts/setup.sh installs nodejs and npm)" >&2; exit 1; }
mkdir -p "$dest"
for spec in "${packages[@]}"; do
  name=${spec%@*}
  folder="$dest/$(echo "$name" | tr '/@' '__' | sed 's/^_//')"
  [ -f "$folder/.complete" ] && continue
  tmp=$(mktemp -d)
  echo "fetch-corpus: $spec"
  (cd "$tmp" && npm pack "$spec" --silent >/dev/null)
  rm -rf "$folder" && mkdir -p "$folder"
  tar -xzf "$tmp"/*.tgz -C "$folder" --strip-components=1
  rm -rf "$tmp"
  touch "$folder/.complete"
done
echo "fetch-corpus: ${#packages[@]} packages in $dest"
