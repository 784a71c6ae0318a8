#!/usr/bin/env bash
# GIVEN a recorded lockstep flight (`coflow run --record`), WHEN the planner alone, on a run
# of its own, is fed the recording's inputs by `coflow replay` (the clock with the team's
# answers, the obstacles, the poses; not the recorded setpoints and path, which are its
# outputs) paced by its answers (--await: the next tick only after its setpoint, as the
# simulator's barrier does), THEN its setpoints and path, recorded by `coflow record`, are
# the recorded ones: the same count, byte for byte, in order (@mcap/core reads both files).
# Usage: planner_replay_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"
src="$2"
js="$src/tests/record/js"
if [ ! -d "$js/node_modules/@mcap/core" ]; then
  echo "planner_replay_test: $js/node_modules missing: run deploy/scripts/setup.sh (npm ci)" >&2
  exit 1
fi
coflow="$build/tools/coflow"
planner="$build/planner/node/coflow_planner"
scenario="$src/deploy/scenarios/single_obstacle.yaml"
tmp="$(mktemp -d)"
pids=()
cleanup() {
  local status=$?
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  # A failure keeps the files (recordings, summaries, logs) to be looked at.
  if [ "$status" -ne 0 ]; then echo "planner_replay_test: failed ($status): files kept in $tmp" >&2; else rm -rf "$tmp"; fi
}
trap cleanup EXIT
domain=$(( ($$ % 200) + 20 ))

echo "== a lockstep flight, recorded"
"$coflow" run --scenario "$scenario" --out "$tmp/run" --clock lockstep --quiet \
  --domain "$domain" --name "planner-replay-test-$$" --record "$tmp/flight.mcap" > /dev/null
# The premise: the recording holds every tick, obstacle, setpoint and path of the flight (a
# tick the recorder missed cannot be replayed, a setpoint it missed not compared). The
# best-effort streams (poses, truth) may have gaps under load: the planner does not need them.
python3 - "$tmp/run/summary.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["record"]
assert r["dropped"] == 0, r
needed = {"coflow/clock", "coflow/obstacles", "coflow/planner/setpoint", "coflow/planner/path"}
seen = {c["topic"]: c for c in r["channels"] if c["topic"] in needed}
assert set(seen) == needed and all(c["missed"] == 0 for c in seen.values()), seen
PY

echo "== the planner alone, fed the recording"
partition="planner-replay-$$"
dds=(--domain "$domain" --partition "$partition")
"$coflow" record --out "$tmp/replayed.mcap" "${dds[@]}" --clock lockstep --reliable \
  > "$tmp/record.json" &
recorder=$!
pids+=("$recorder")
"$planner" --scenario "$scenario" --clock lockstep "${dds[@]}" --out "$tmp/planner" \
  > "$tmp/planner.log" 2>&1 &
planner_pid=$!
pids+=("$planner_pid")
# --expect-readers 1: the recorder reads every topic; the planner, should it match later,
# still gets tick 0 (the clock is transient local) and the replay waits for its answer.
"$coflow" replay "$tmp/flight.mcap" --rate 0 --order publish --expect-readers 1 --wait 60 \
  "${dds[@]}" --exclude coflow/planner/setpoint --exclude coflow/planner/path \
  --await coflow/planner/setpoint > "$tmp/replay.json"
# The replay ends with the recorded finished tick: the planner ends on it.
wait "$planner_pid" || { cat "$tmp/planner.log" >&2; exit 1; }
kill -TERM "$recorder"
wait "$recorder"
python3 - "$tmp/replay.json" "$tmp/record.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["answer_timeouts"] == 0 and r["ticks_awaited"] == r["answers"] > 0, r
assert r["excluded_channels"] == 2, r
rec = json.load(open(sys.argv[2]))
assert rec["dropped"] == 0 and rec["missed"] == 0, rec
print(f"replayed {r['messages']} messages, {r['ticks_awaited']} ticks answered")
PY
for topic in coflow/planner/setpoint coflow/planner/path; do
  node "$js/check_recording.mjs" --same-topic "$topic" "$tmp/flight.mcap" "$tmp/replayed.mcap"
done
echo "planner_replay_test: passed"
