#!/usr/bin/env bash
# Installs every build, test and demo dependency of dynavoid from Debian 12's
# packages. Idempotent: quiet and fast when everything is already there.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  # DDS: Fast DDS 2.9, Fast CDR, the IDL code generator and the fastdds tool
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # algorithms and plumbing
  libeigen3-dev libpcl-dev libnlopt-cxx-dev libyaml-cpp-dev libspdlog-dev
  libcli11-dev nlohmann-json3-dev libsystemd-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # report pictures (scripts/plot_report.py)
  python3 python3-matplotlib
  # deployment checks (systemd-analyze) and other-vendor / multi-host tests
  systemd iproute2 cyclonedds-dev cyclonedds-tools
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
