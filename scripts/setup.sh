#!/usr/bin/env bash
# Installs the Debian packages VEPRO builds, tests and benchmarks with; idempotent, as root or through sudo.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ccache
  clang libclang-rt-14-dev          # libFuzzer and the sanitizer runtimes
  libeigen3-dev libboost-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libedit-dev                       # line editing for `vepro debug`
  libpng-dev                        # the plots' palette PNGs; libpng reads rsvg-convert's PNGs in the import check
  zlib1g-dev                        # CRC-32 of the object files and network frames
  libcairo2-dev fonts-dejavu-core   # `vepro plot`: PNG, SVG and PDF through cairo, its labels in DejaVu Sans
  chromium                          # test-only: the headless browser that opens view.html (tests/export/view_browser.sh); docs screenshots
  libzstd-dev liblzma-dev zstd xz-utils   # benchmark-only comparison codecs
  libpolyclipping-dev               # Clipper: the import's region union and stroke outlines; cross-check of AMOBS
  linuxcnc-uspace                   # test-only: LinuxCNC's rs274 reads the `vepro gcode` export
  libpugixml-dev                    # the XML parser under `vepro import`
  librsvg2-bin                      # test-only: rsvg-convert, the reference renderer for the import check
  neovim                            # test-only: the docs' nvim-dap snippet (tests/editors/nvim.test.js)
)
# npm fetches the public test drawings (scripts/fetch-corpus.sh) and the viewer's packages (scripts/fetch-web.sh); a machine with Node.js from elsewhere keeps it.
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
