#!/usr/bin/env bash
# Configures (once) and builds coflow incrementally: Release with debug info, Ninja, ccache.
# Usage: build.sh [BUILD_DIR] [extra cmake -D options...]
# COFLOW_BUILD_TARGET=coflow_demo builds only that target (deploy/demo.sh); default: all.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
shift || true

# ccache: paths relative to the checkout, so that another clone (CI) hits the same cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"
jobs="$(nproc)"
if [ ! -f "$build/build.ninja" ] || [ $# -gt 0 ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
fi
cmake --build "$build" -j "$jobs" ${COFLOW_BUILD_TARGET:+--target "$COFLOW_BUILD_TARGET"}
