#!/usr/bin/env bash
# Installs dependencies, builds, and runs the default test suite (everything but the tests
# labelled `extended`; run those with: ctest --test-dir build -L extended).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -LE extended -j"$(nproc)" --timeout 1500
