#!/usr/bin/env bash
# Installs the Debian packages VEPRO builds with (and, with --test, those its tests and benchmarks add); idempotent, as root or through sudo.
# Usage: scripts/setup.sh [--test]
set -euo pipefail

# What building vepro and running the main job (scripts/main.sh) take.
packages=(
  build-essential cmake ninja-build pkg-config git ccache
  libeigen3-dev libboost-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libedit-dev                       # line editing for `vepro debug`
  libpng-dev                        # the plots' palette PNGs
  zlib1g-dev                        # CRC-32 of the object files and network frames; SVGZ drawings inflated
  libcairo2-dev fonts-dejavu-core   # `vepro plot`: PNG, SVG and PDF through cairo, its labels in DejaVu Sans
  libpolyclipping-dev               # Clipper: the import's region union and stroke outlines
  libpugixml-dev                    # the XML parser under `vepro import`
  libtomlplusplus-dev               # toml++: the tool library and machine defaults (vepro.toml)
  libdxflib-dev                     # QCAD's DXF reader under `vepro import` of .dxf drawings
  zstd                              # the main job's size table (examples/cases/run-all.sh)
)
# What the tests, benchmarks and fuzzers add (scripts/test.sh): `setup.sh --test`.
test_packages=(
  clang libclang-rt-14-dev          # libFuzzer and the sanitizer runtimes
  libgtest-dev libgmock-dev libbenchmark-dev
  chromium                          # the headless browser that opens view.html (tests/export/view_browser.sh); docs screenshots
  libzstd-dev liblzma-dev xz-utils  # the ΔY10 benchmark's comparison codecs
  linuxcnc-uspace                   # LinuxCNC's rs274 reads the `vepro gcode` export
  librsvg2-bin                      # rsvg-convert, the reference renderer for the import check; libpng reads its PNGs
  python3-ezdxf                     # writes the DXF test parts and their SVG twins (tests/drawing/dxf)
  neovim                            # the docs' nvim-dap snippet (tests/editors/nvim.test.js)
)
case "${1:-}" in
  --test) packages+=("${test_packages[@]}") ;;
  "") ;;
  *) echo "setup: error: unknown argument '$1' (usage: setup.sh [--test])" >&2; exit 2 ;;
esac
# npm fetches three.js for `vepro view` (scripts/fetch-web.sh) and the public test drawings (scripts/fetch-corpus.sh); a machine with Node.js from elsewhere keeps it.
command -v npm >/dev/null || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
