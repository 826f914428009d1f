#!/usr/bin/env bash
# The Debian package: cpack builds dynavoid_<version>_amd64.deb from this build
# tree's binaries, dpkg -x unpacks it into a scratch root, and the layout, the
# Depends line and the units' paths must be what the README and the units promise.
#   deb.sh BUILD_DIR VERSION BINARY...
set -uo pipefail
build=$1 version=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

if ! cpack --config "$build/CPackConfig.cmake" -B "$tmp/pkg" > "$tmp/cpack.log" 2>&1; then
  cat "$tmp/cpack.log"
  # cpack copies every binary before stripping it: about 130 MB in $TMPDIR.
  df -h "$tmp" | sed 's/^/disk: /'
  echo "FAIL: cpack"
  exit 1
fi
deb=$tmp/pkg/dynavoid_${version}_amd64.deb
[ -f "$deb" ] || { ls "$tmp/pkg"; echo "FAIL: no $(basename "$deb")"; exit 1; }
echo "built $(basename "$deb"): $(du -h "$deb" | cut -f1)"
root=$tmp/root
dpkg -x "$deb" "$root"

# Control fields.
[ "$(dpkg-deb -f "$deb" Package)" = dynavoid ] || fail "Package is not dynavoid"
[ "$(dpkg-deb -f "$deb" Architecture)" = amd64 ] || fail "Architecture is not amd64"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
# From dpkg-shlibdeps, for what the binaries link (PCL only in the benchmarks: not here).
for p in libfastrtps libfastcdr libnlopt libyaml-cpp libspdlog libsystemd0 fastdds-tools python3-matplotlib; do
  echo "$depends" | grep -Eq "(^|, )$p[0-9.a-z-]*( \(|,|$)" || fail "Depends lacks $p"
done

# apt would install it here: every dependency is a Debian 12 package (installed by
# scripts/setup.sh), nothing conflicts.
apt-get install -s "$deb" > "$tmp/apt.log" 2>&1 && grep -q '^Inst dynavoid ' "$tmp/apt.log" ||
  { cat "$tmp/apt.log"; fail "apt-get install -s cannot install the package"; }

# Binaries, in usr/bin, runnable from the unpacked root against the system's libraries.
for b in "$@"; do
  if [ ! -x "$root/usr/bin/$b" ]; then
    fail "usr/bin/$b missing"
  elif ! "$root/usr/bin/$b" --help > /dev/null 2>&1; then
    fail "usr/bin/$b --help does not run"
  fi
done
[ -z "$(ls "$root/usr/bin" | grep -v '^dynavoid-')" ] || fail "usr/bin holds more than dynavoid-*: $(ls "$root/usr/bin")"

# Configs, DDS profiles, env file, plotter, README.
for f in usr/share/dynavoid/config/{camera,egomotion,perception,planner,bridge,sim}.yaml \
         usr/share/dynavoid/config/scenarios/{smoke,crossing-20,perception-hover,system-demo}.yaml \
         usr/share/dynavoid/dds/profiles.xml usr/share/dynavoid/systemd/dynavoid.env \
         usr/share/dynavoid/plot_report.py usr/share/doc/dynavoid/README.md; do
  [ -f "$root/$f" ] || fail "$f missing"
done
[ -e "$root/usr/share/dynavoid/config/dds" ] && fail "config/dds should be only under usr/share/dynavoid/dds"

# Units in /usr/lib/systemd/system (systemd's search path; /lib is /usr/lib on Debian 12);
# every ExecStart binary is in the package.
units=$(cd "$root/usr/lib/systemd/system" 2>/dev/null && ls)
echo "units: $(echo $units)"
for u in dynavoid.target dynavoid-{camera,egomotion,perception,planner,bridge}.service micro-xrce-dds-agent.service; do
  echo "$units" | grep -qx "$u" || fail "usr/lib/systemd/system/$u missing"
done
for exe in $(grep -ho '^ExecStart=/usr/bin/dynavoid-[a-z]*' "$root"/usr/lib/systemd/system/*.service | cut -d= -f2); do
  [ -x "$root$exe" ] || fail "a unit starts $exe, which the package does not hold"
done

if [ $fails -gt 0 ]; then
  echo "$fails check(s) failed; package contents:"
  dpkg-deb -c "$deb" | awk '{print $6}'
  exit 1
fi
echo "deb: layout, Depends and units as expected"
