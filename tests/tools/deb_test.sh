#!/usr/bin/env bash
# GIVEN a built tree WHEN `cpack -G DEB` packages it and the .deb is unpacked into a temporary
# folder (dpkg-deb -x, no dpkg database touched) THEN the unpacked executables answer
# --version with the build's own line, the plot scripts, shared files and docs are in it, the
# processes read their shared files from it, and Depends names Debian's Fast DDS.
set -euo pipefail
build="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "deb_test: $*" >&2; exit 1; }

cpack --config "$build/CPackConfig.cmake" -G DEB -B "$tmp/out" >"$tmp/cpack.log" 2>&1 ||
  { cat "$tmp/cpack.log" >&2; fail "cpack failed"; }
version="$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build/CPackConfig.cmake")"
arch="$(dpkg --print-architecture)"
deb="$tmp/out/coflow_${version}_${arch}.deb"
[ -f "$deb" ] || fail "no $deb (made: $(ls "$tmp/out"))"

depends="$(dpkg-deb -f "$deb" Depends)"
echo "Depends: $depends"
grep -q 'libfastrtps' <<<"$depends" || fail "Depends does not name libfastrtps: $depends"
grep -q 'python3-matplotlib' <<<"$depends" || fail "Depends does not name python3-matplotlib"

dpkg-deb -x "$deb" "$tmp/root"
usr="$tmp/root/usr"
want="$("$build/tools/coflow" --version)"
for exe in coflow coflow_planner coflow_agent coflow_sim coflow_mocap_bridge coflow_px4_bridge \
           coflow_arm_bridge; do
  [ -x "$usr/bin/$exe" ] || fail "$exe is not in the package"
  # No RUNPATH into the build tree: the unpacked binary must stand on system libraries.
  if readelf -d "$usr/bin/$exe" | grep -qE 'R(UN)?PATH'; then
    fail "$exe has an RPATH: $(readelf -d "$usr/bin/$exe" | grep -E 'R(UN)?PATH')"
  fi
  got="$("$usr/bin/$exe" --version)" || fail "$exe --version failed"
  [ "$got" = "$want" ] || fail "$exe --version is '$got', the build says '$want'"
done
for f in share/coflow/tools/plot_run.py share/coflow/tools/plot_plan.py \
         share/coflow/profiles/loopback.xml share/coflow/scenarios/single_obstacle.yaml \
         share/doc/coflow/README.md share/doc/coflow/docs/deployment.md \
         lib/cmake/coflow/coflowConfig.cmake include/coflow/planner/offline.hpp; do
  [ -f "$usr/$f" ] || fail "$f is not in the package"
done
# The unpacked coflow finds its own share/coflow (the default scenario comes from there).
out="$("$usr/bin/coflow" check --scenario "$usr/share/coflow/scenarios/single_obstacle.yaml")" ||
  fail "the unpacked coflow check failed: $out"
# The unpacked processes read the DDS profile beside their bin/, not the source tree's: a
# spoilt copy there is refused by name (exit 2) before any participant exists.
echo "not xml <" >"$usr/share/coflow/profiles/loopback.xml"
set +e
err="$(timeout 30 "$usr/bin/coflow_planner" --scenario "$usr/share/coflow/scenarios/single_obstacle.yaml" \
                    --clock wall --domain 7 2>&1 >/dev/null)"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "coflow_planner with a spoilt profile exited $rc, not 2"
grep -q "cannot load DDS profiles from $usr/share/coflow/profiles/loopback.xml" <<<"$err" ||
  fail "the unpacked coflow_planner did not read its own share/coflow: $err"
echo "$want: $(basename "$deb"), $(dpkg-deb -c "$deb" | wc -l) entries"
