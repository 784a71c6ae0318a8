#!/usr/bin/env bash
# coflow view end to end: the page in Debian's headless Chromium (puppeteer-core, pinned in
# tests/view/js, npm ci by setup.sh) during a lockstep flight (tests/view/js/view_check.mjs).
# Usage: view_test.sh BUILD_DIR SOURCE_DIR ARTIFACT_DIR [secure]
# secure: the team and the view with DDS Security (coflow security init), the view as the
# operator identity: the page's buttons publish missions that the planner accepts.
set -euo pipefail
build="$1"
src="$2"
artifacts="$3"
secure="${4:-}"
js="$src/tests/view/js"
if [ ! -d "$js/node_modules/puppeteer-core" ]; then
  echo "view_test: $js/node_modules missing: run deploy/scripts/setup.sh (npm ci)" >&2
  exit 1
fi
if [ ! -x /usr/bin/chromium ]; then
  echo "view_test: /usr/bin/chromium missing: run deploy/scripts/setup.sh" >&2
  exit 1
fi
coflow="$build/tools/coflow"
scenario="$src/deploy/scenarios/single_obstacle.yaml"
tmp="$(mktemp -d)"
view_pid=""
cleanup() {
  [ -n "$view_pid" ] && kill -TERM "$view_pid" 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'echo "view_test: failed at line $LINENO: $BASH_COMMAND" >&2; cat "$tmp/view.err" >&2 2>/dev/null || true' ERR
name="view-test-$$"
domain=$(( ($$ % 200) + 20 ))
rm -rf "$artifacts"
mkdir -p "$artifacts"
security=()
if [ "$secure" = "secure" ]; then
  "$coflow" security init "$tmp/keys" --team "$scenario" > /dev/null
  security=(--security "$tmp/keys")
fi

# The view first, on any free port: it serves the page while it looks for the run. Its
# first line says where.
mkfifo "$tmp/view.fifo"
"$coflow" view --run "$name" --wait 120 --port 0 --scenario "$scenario" "${security[@]}" > "$tmp/view.fifo" 2> "$tmp/view.err" &
view_pid=$!
exec 3< "$tmp/view.fifo"
first=""
read -r -t 60 first <&3 || true
url="$(sed -n 's/^coflow view: \(http:[^ ]*\)$/\1/p' <<< "$first")"
[ -n "$url" ] || { echo "view_test: coflow view printed no address: '$first'" >&2; cat "$tmp/view.err" >&2; exit 1; }
cat <&3 > "$tmp/view.out" &

# Bad input to the command is one line and exit 2: an address that is not one, the port
# the view above holds.
one_line_exit_2() {
  local rc=0
  "$coflow" view "$@" --domain "$domain" > /dev/null 2> "$tmp/bad.err" || rc=$?
  if [ "$rc" -ne 2 ] || [ "$(wc -l < "$tmp/bad.err")" -ne 1 ]; then
    echo "view_test: coflow view $* gave exit $rc and:" >&2
    cat "$tmp/bad.err" >&2
    exit 1
  fi
}
one_line_exit_2 --bind not-an-address
port="$(sed -n 's/.*:\([0-9]*\)\/$/\1/p' <<< "$url")"
one_line_exit_2 --port "$port"
grep -q "Address already in use" "$tmp/bad.err"
echo "view_test: $url"

node "$js/view_check.mjs" "$url" "$artifacts" 2 -- \
  "$coflow" run --scenario "$scenario" --out "$tmp/run" --clock lockstep --quiet \
  --domain "$domain" --name "$name" "${security[@]}"
kill -TERM "$view_pid"
wait "$view_pid" || { echo "view_test: coflow view exited $?" >&2; exit 1; }
view_pid=""
cp "$tmp/view.out" "$artifacts/view.out"
cp "$tmp/run/logs/coflow_planner.log" "$artifacts/" 2>/dev/null || true
grep -q "^coflow view: mission hold seq=" "$tmp/view.out"
if [ "$secure" = "secure" ]; then
  grep -q "^coflow view: watching run $name, .*DDS Security as operator$" "$tmp/view.out" ||
    { echo "view_test: the view did not join as the operator identity" >&2; exit 1; }
fi
echo "view_test: passed; artifacts in $artifacts"
