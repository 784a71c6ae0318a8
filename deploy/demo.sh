#!/usr/bin/env bash
# The main job: set up, build, and fly the default scenario (the paper's single
# obstacle) on loopback DDS. Extra arguments go to `coflow run`.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/scripts/setup.sh"
# Only what the flight runs (the processes, coflow, the plot scripts): not the tests.
COFLOW_BUILD_TARGET=coflow_demo "$root/deploy/scripts/build.sh" "$root/build"
out="${COFLOW_OUT:-$root/runs/demo}"
exec "$root/build/tools/coflow" demo --out "$out" "$@"
