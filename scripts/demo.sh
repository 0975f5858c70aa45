#!/usr/bin/env bash
# README command 1: install dependencies, build, and run the main job on the
# bundled demo. Outputs go to ./demo-output.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
export ALSOFT_DRIVERS=${ALSOFT_DRIVERS:-null}
./build/app/fala demo -o demo-output
