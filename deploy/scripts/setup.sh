#!/usr/bin/env bash
# Installs the Debian packages coflow needs, when any is missing (idempotent).
# Run as root, or as a user with sudo. `setup.sh bench` also installs what the benchmarks
# use beyond that (packages-bench.txt).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
lists=("$here/packages.txt")
[ "${1:-}" = "bench" ] && lists+=("$here/packages-bench.txt")
mapfile -t wanted < <(cat "${lists[@]}" | grep -v '^\s*#' | sed '/^\s*$/d')
missing=()
for p in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && continue
  # A command another package brings (npm inside a nodejs build that provides it) counts.
  command -v "$p" >/dev/null 2>&1 && continue
  missing+=("$p")
done
# The reference MCAP reader of the recording tests, at the versions package-lock.json pins.
npm_ci() {
  local js="$here/../../tests/record/js"
  if [ -f "$js/package-lock.json" ] && [ ! -d "$js/node_modules" ] && command -v npm >/dev/null; then
    echo "coflow setup: npm ci in tests/record/js"
    (cd "$js" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}
if [ ${#missing[@]} -eq 0 ]; then
  npm_ci
  exit 0
fi
echo "coflow setup: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "coflow setup: need root or sudo to install packages" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_ci
