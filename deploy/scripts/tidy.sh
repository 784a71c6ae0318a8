#!/usr/bin/env bash
# clang-tidy (14, Debian's) with the repository's .clang-tidy over coflow's own sources:
# the components' .cpp files in BUILD_DIR's compile_commands.json (the build exports it;
# build first: the sources include the fastddsgen headers generated there). Not checked:
# the generated code itself and tests/ (gtest macros are noise to most checks, and they
# would double the run time). Prints one line per finding and a total; exit 1 on any.
# Usage: tidy.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
if [ ! -f "$build/compile_commands.json" ]; then
  echo "coflow tidy: no $build/compile_commands.json (run deploy/scripts/build.sh first)" >&2
  exit 2
fi
sources="^$root/(agent|planner|sim|mocap_bridge|hardware_bridge|runtime|tools)/"
command -v run-clang-tidy >/dev/null || {
  echo "coflow tidy: run-clang-tidy not found (deploy/scripts/setup.sh installs it)" >&2
  exit 2
}
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
# run-clang-tidy's own status is not used: the findings are counted from its output.
run-clang-tidy -p "$build" -quiet -j "$(nproc)" "$sources" >"$log" 2>&1 || true
# run-clang-tidy always colours its output: the colour codes are dropped first. A message
# of several lines (e.g. the padding check's) is cut to its first line plus its [check].
# A crashed clang-tidy is a finding too (its file was not checked). A header's finding is
# reported once per file that includes it: each is listed once.
mapfile -t findings < <(sed 's/\x1b\[[0-9;]*m//g' "$log" | awk '
  /^[^ ]+:[0-9]+:[0-9]+: (warning|error): / {
    if (open != "") print open
    open = ""
    if ($0 ~ /\]$/) print; else open = $0
    next
  }
  open != "" && /\[[a-zA-Z0-9.,-]+\]$/ { match($0, /\[[a-zA-Z0-9.,-]+\]$/)
    print open " " substr($0, RSTART); open = ""; next }
  /: terminated by signal / { print }
  END { if (open != "") print open }' | sed "s|^$root/||" | sort -u)
if [ ${#findings[@]} -gt 0 ]; then
  printf '%s\n' "${findings[@]}"
fi
echo "coflow tidy: ${#findings[@]} finding(s)"
[ ${#findings[@]} -eq 0 ]
