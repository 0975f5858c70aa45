#!/usr/bin/env bash
# README command 2: install dependencies, build, and run the whole test suite.
# Works with no display and no sound card: GUI tests start their own Xvfb
# (xvfb-run), audio uses OpenAL Soft's null driver.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
export ALSOFT_DRIVERS=null
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build --output-on-failure -j "$jobs" "$@"
