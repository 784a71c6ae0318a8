#!/usr/bin/env bash
# GIVEN a built tree WHEN it is installed into a temporary prefix and examples/plan_path is
# configured with find_package(coflow CONFIG) against that prefix alone, built and run
# THEN it plans past the obstacle: reached, clear of it, within the speed limit.
set -euo pipefail
build="$1"
example="$2"
src="$(cd "$example/../.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "example_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1 ||
  { cat "$tmp/install.log" >&2; fail "cmake --install failed"; }
# The source tree is out of sight: only the installed headers and targets can serve.
cmake -S "$example" -B "$tmp/ex" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DCMAKE_PREFIX_PATH="$tmp/prefix" >"$tmp/configure.log" 2>&1 ||
  { cat "$tmp/configure.log" >&2; fail "configure against the install failed"; }
grep -q "$tmp/prefix/lib/cmake/coflow" "$tmp/ex/CMakeCache.txt" ||
  fail "coflow was not found in the temporary prefix"
cmake --build "$tmp/ex" >"$tmp/build.log" 2>&1 ||
  { cat "$tmp/build.log" >&2; fail "the example did not build"; }
if grep -qE -- "(-I|-isystem )$src/(runtime|planner|agent|sim|mocap_bridge)" "$tmp/ex/compile_commands.json"; then
  fail "the example compiled with the source tree's headers"
fi
set +e
output="$("$tmp/ex/plan_path")"
rc=$?
set -e
echo "$output"
[ "$rc" -eq 0 ] || fail "plan_path exited $rc"
grep -qx 'reached: yes' <<<"$output" || fail "not reached"
awk '/^arrival_time_s:/ {ok = ($2 > 0)} END {exit !ok}' <<<"$output" || fail "no arrival time"
awk '/^min_clearance_m:/ {ok = ($2 >= 0)} END {exit !ok}' <<<"$output" ||
  fail "the path enters the inflated obstacle"
awk '/^max_speed_mps:/ {v = $2; lim = $4; sub(/\)/, "", lim); ok = (v <= lim + 1e-9)} END {exit !ok}' \
  <<<"$output" || fail "speed over the limit"
