#!/usr/bin/env bash
# clang-tidy (14, Debian's) with the repository's .clang-tidy over coflow's own sources:
# the components' .cpp files in BUILD_DIR's compile_commands.json (the build exports it;
# build first: the sources include the fastddsgen headers generated there), their headers
# through HeaderFilterRegex. Not checked: the generated code itself and tests/ (gtest macros
# are noise to most checks, and they would double the run time). Each file's findings are
# cached by what decides them (tidy.py says how), in COFLOW_TIDY_CACHE (default
# ~/.cache/coflow-tidy): a first pass takes about 30 min on two cores, a pass after a change
# checks only the files it reaches. Prints one line per finding and a total; exit 1 on any.
# Usage: tidy.sh [BUILD_DIR [PATH...]] (PATHs: only the files under them, e.g. tools/coflow)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
command -v clang-tidy >/dev/null || {
  echo "coflow tidy: clang-tidy not found (deploy/scripts/setup.sh installs it)" >&2
  exit 2
}
build="${1:-$root/build}"
shift || true
exec python3 "$root/deploy/scripts/tidy.py" "$build" "$@"
