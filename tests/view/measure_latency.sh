#!/usr/bin/env bash
# coflow view's latency, sample to page (docs/view.md): one flight of SCENARIO on CLOCK with
# the page open in headless Chromium. Not a test (no assertion); run inside a network
# namespace like the tests:
#   unshare -n bash -c "ip link set lo up; bash tests/view/measure_latency.sh build wall"
# Usage: measure_latency.sh BUILD_DIR [lockstep|wall] [SCENARIO]
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$1"
clock="${2:-wall}"
scenario="${3:-$src/deploy/scenarios/single_obstacle.yaml}"
coflow="$build/tools/coflow"
tmp="$(mktemp -d)"
view_pid=""
cleanup() {
  [ -n "$view_pid" ] && kill -TERM "$view_pid" 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
name="view-latency-$$"
mkfifo "$tmp/view.fifo"
"$coflow" view --run "$name" --wait 120 --port 0 --scenario "$scenario" > "$tmp/view.fifo" &
view_pid=$!
exec 3< "$tmp/view.fifo"
read -r -t 60 first <&3
url="$(sed -n 's/^coflow view: \(http:[^ ]*\)$/\1/p' <<< "$first")"
cat <&3 > /dev/null &
node "$src/tests/view/js/measure_latency.mjs" "$url" -- \
  "$coflow" run --scenario "$scenario" --out "$tmp/run" --clock "$clock" --quiet --name "$name"
