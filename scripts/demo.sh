#!/usr/bin/env bash
# The README's demo command: installs what is missing, builds, flies the default
# scenario (config/scenarios/system-demo.yaml) through all six processes and
# prints where the report and pictures are. Pass another scenario as $1.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh >/dev/null
SCENARIO=${1:-config/scenarios/system-demo.yaml}
OUT=${OUT:-runs/$(basename "$SCENARIO" .yaml)-$(date +%Y%m%d-%H%M%S)}
shift || true
exec build/bin/dynavoid-run "$SCENARIO" --out "$OUT" "$@"
