#!/usr/bin/env bash
# coflow record and replay end to end, read back by the reference reader (@mcap/core):
#  1. a lockstep flight recorded with `coflow run --record`; @mcap/core's indexed reader
#     finds every channel, schema and per-channel count that the recorder says it wrote;
#  2. that recording replayed (unpaced) into a `coflow record` of another partition, once
#     with zstd and once with lz4 chunks: the same payloads, byte for byte, in order, on
#     every topic, read back by @mcap/core (decompressing them).
# Usage: record_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"
src="$2"
js="$src/tests/record/js"
if [ ! -d "$js/node_modules/@mcap/core" ]; then
  echo "record_test: $js/node_modules missing: run deploy/scripts/setup.sh (npm ci)" >&2
  exit 1
fi
coflow="$build/tools/coflow"
tmp="$(mktemp -d)"
recorders=()
cleanup() {
  local status=$?
  for pid in "${recorders[@]}"; do kill "$pid" 2>/dev/null || true; done
  # A failure keeps the files (recordings, summaries, the run's logs) to be looked at.
  if [ "$status" -ne 0 ]; then echo "record_test: failed ($status): files kept in $tmp" >&2; else rm -rf "$tmp"; fi
}
trap cleanup EXIT
domain=$(( ($$ % 200) + 20 ))

echo "== a lockstep flight, recorded"
"$coflow" run --scenario "$src/deploy/scenarios/single_obstacle.yaml" --out "$tmp/run" \
  --clock lockstep --quiet --domain "$domain" --name "record-test-$$" \
  --record "$tmp/flight.mcap" > "$tmp/run.json"
node "$js/check_recording.mjs" "$tmp/flight.mcap" "$tmp/run/summary.json"
python3 - "$tmp/run/summary.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["record"]
assert r["dropped"] == 0, r
print(f"recorded {r['messages']} messages, {r['bytes']} bytes, {r['missed']} missed")
PY

for compression in zstd lz4; do
  echo "== replayed into a $compression recording"
  "$coflow" record --out "$tmp/replay_$compression.mcap" --compression "$compression" \
    --domain "$domain" --partition "replay-$$" --clock lockstep --reliable > "$tmp/replay_$compression.json" &
  recorders+=("$!")
  # --expect-readers: the replay starts once the recorder's readers matched every topic.
  "$coflow" replay "$tmp/flight.mcap" --rate 0 --expect-readers 1 --wait 60 \
    --domain "$domain" --partition "replay-$$" > "$tmp/replayed.json"
  # Every sample is acknowledged, so in the recorder's readers: stop it (SIGTERM: a
  # background job ignores SIGINT), it writes them all.
  kill -TERM "${recorders[-1]}"
  wait "${recorders[-1]}"
  node "$js/check_recording.mjs" "$tmp/replay_$compression.mcap" "$tmp/replay_$compression.json"
  python3 - "$tmp/replay_$compression.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["dropped"] == 0 and r["missed"] == 0, r
print(f"{r['compression']}: {r['messages']} messages, {r['bytes']} bytes")
PY
  node "$js/check_recording.mjs" --same "$tmp/flight.mcap" "$tmp/replay_$compression.mcap"
done
echo "record_test: passed"
