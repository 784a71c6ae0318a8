#!/usr/bin/env bash
# The whole test suite: set up, build, then run every test inside a network namespace
# of its own (only loopback up), so that no test can send anything beyond this host.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/scripts/setup.sh"
# The code as .clang-format says (clang-format 14), before anything is built.
"$root/deploy/scripts/check_format.sh"
"$root/deploy/scripts/build.sh" "$root/build"
# clang-tidy with the repository's .clang-tidy: one finding fails the run. Each file's
# findings are cached by what decides them (docs/conventions.md): a first pass on a machine
# takes about 30 min on two cores, later ones check only what changed.
"$root/deploy/scripts/tidy.sh" "$root/build"
jobs="$(nproc)"
run_isolated() {
  if [ "$(id -u)" -eq 0 ]; then
    unshare -n -- sh -c 'ip link set lo up && exec "$@"' sh "$@"
  else
    # Unprivileged: a user namespace maps us to root inside, just for the network.
    unshare -rn -- sh -c 'ip link set lo up && exec "$@"' sh "$@"
  fi
}
# A crashing process leaves its core (where core_pattern says; "core": in its working
# directory), and coflow says "(core dumped)": a rare crash is then more than a line.
ulimit -c unlimited 2>/dev/null || true
run_isolated ctest --test-dir "$root/build" --output-on-failure -j "$jobs" --timeout 600 "$@"
