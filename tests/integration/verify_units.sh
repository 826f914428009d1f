#!/usr/bin/env bash
# systemd-analyze verify on every unit in scripts/systemd/, with ExecStart pointed
# at the build tree's binaries (verify checks that the executable exists).
set -euo pipefail
src=$1 bin=$2
command -v systemd-analyze >/dev/null || { echo "systemd-analyze missing (scripts/setup.sh installs systemd)"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for f in "$src"/scripts/systemd/*.service "$src"/scripts/systemd/*.target; do
  sed -e "s#/usr/bin/dynavoid-#$bin/dynavoid-#" -e "s#/usr/local/bin/MicroXRCEAgent#/bin/true#" "$f" > "$tmp/$(basename "$f")"
done
cd "$tmp"
systemd-analyze verify --man=no ./*.service ./*.target
echo "verified: $(ls | tr '\n' ' ')"
