#!/usr/bin/env bash
# Sets everything up, builds vepro and runs the main job: the Rabbit pocketing case, end to end, into out/rabbit/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/fetch-web.sh build/web   # three.js, bundled into `vepro view` at build time
jobs=${VEPRO_JOBS:-$(nproc)}
export CCACHE_BASEDIR=$PWD   # cache hits across clones in different folders
# Tests and benchmarks are scripts/test.sh's (their packages too).
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DVEPRO_TESTS=OFF -DVEPRO_BENCH=OFF >/dev/null
cmake --build build/release -j "$jobs" --target vepro vepro_manual vepro_gen_cases   # vepro_manual: the man page and completions `cmake --install` takes
exec ./examples/cases/run-all.sh --vepro build/release/cli/vepro --out out rabbit
