#!/usr/bin/env bash
# GIVEN a recorded lockstep flight (`coflow run --record`), WHEN the planner alone, on a run
# of its own, is fed the recording's inputs by `coflow replay` (the clock with the team's
# answers, the obstacles, the poses; not the recorded setpoints and path, which are its
# outputs) paced by its answers (--await: the next tick only after its setpoint, as the
# simulator's barrier does), THEN its setpoints and path, recorded by `coflow record`, are
# the recorded ones: every tick answered, and each setpoint byte for byte the recorded one of
# its step (@mcap/core reads both files). Under load a recorder may miss a few setpoints (the
# planner's writer keeps the last only; each recorder counts what it missed): the steps both
# files hold are compared, and each file's setpoints plus its missed must be every tick.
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
# The premise: the recording holds every tick and obstacle (a tick the recorder missed
# cannot be replayed) and the path; the best-effort poses and truth may have gaps under load
# (the planner does not need them), the setpoints too (compared by step, below).
python3 - "$tmp/run/summary.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["record"]
assert r["dropped"] == 0, r
needed = {"coflow/clock", "coflow/obstacles", "coflow/planner/path"}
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
node "$js/check_recording.mjs" --same-steps coflow/planner/setpoint "$tmp/flight.mcap" \
  "$tmp/replayed.mcap" > "$tmp/steps.out"
head -n 1 "$tmp/steps.out" > "$tmp/steps.json"  # its first line: {"a", "b", "both"}
node "$js/check_recording.mjs" --same-topic coflow/planner/path "$tmp/flight.mcap" "$tmp/replayed.mcap"
python3 - "$tmp/replay.json" "$tmp/run/summary.json" "$tmp/record.json" "$tmp/steps.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["answer_timeouts"] == 0 and r["ticks_awaited"] == r["answers"] > 0, r
assert r["excluded_channels"] == 2, r
ticks = r["answers"]
def setpoint_missed(rec):
    assert rec["dropped"] == 0, rec
    return next(c["missed"] for c in rec["channels"] if c["topic"] == "coflow/planner/setpoint")
flight = json.load(open(sys.argv[2]))["record"]
again = json.load(open(sys.argv[3]))
steps = json.load(open(sys.argv[4]))
# Every tick the planner answered is a setpoint in each file or one its recorder missed.
assert steps["a"] + setpoint_missed(flight) == ticks, (steps, ticks)
assert steps["b"] + setpoint_missed(again) == ticks, (steps, ticks)
# What the replay's recorder missed is the live planner's setpoints only (the replayed
# topics come from writers that keep every sample).
assert again["missed"] == setpoint_missed(again), again
print(f"{ticks} ticks answered; {steps['both']} setpoints in both files, each the same bytes "
      f"(recorded {steps['a']}, replayed {steps['b']})")
PY
echo "planner_replay_test: passed"
