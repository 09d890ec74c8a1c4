#!/usr/bin/env bash
# Makes the README's and docs/reference/outputs.md's pictures of the Rabbit from the main job's outputs (./scripts/main.sh
# writes them into out/rabbit/): the top-view plot, copied, and a screenshot of view.html in headless chromium.
# Usage: scripts/docs-images.sh [OUT_DIR] [IMG_DIR]   (defaults out/rabbit and docs/img)
set -euo pipefail
cd "$(dirname "$0")/.."
job=${1:-out/rabbit} img=${2:-docs/img}
for f in "$job/rabbit-top.png" "$job/view.html"; do
  [ -f "$f" ] || { echo "docs-images: error: $f not found: run ./scripts/main.sh first" >&2; exit 1; }
done
chromium=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chromium" ] || { echo "docs-images: error: chromium not found (scripts/setup.sh installs it)" >&2; exit 1; }
mkdir -p "$img"
cp "$job/rabbit-top.png" "$img/rabbit-top.png"
# WebGL through SwiftShader (no GPU needed); the virtual time budget lets the page load, parse and draw first;
# the page opens half way through the job, drawn up to the tool.
"$chromium" --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader --hide-scrollbars \
  --window-size=1100,640 --virtual-time-budget=15000 --screenshot="$PWD/$img/rabbit-view.png" \
  "file://$(cd "$job" && pwd)/view.html#setpoint=300000&upto=1" 2>/dev/null
[ -s "$img/rabbit-view.png" ] || { echo "docs-images: error: chromium wrote no screenshot" >&2; exit 1; }
echo "docs-images: $img/rabbit-top.png ($(stat -c %s "$img/rabbit-top.png") bytes), $img/rabbit-view.png ($(stat -c %s "$img/rabbit-view.png") bytes)"
