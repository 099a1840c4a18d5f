#!/usr/bin/env bash
# Builds the spinal side of the peer comparison (release) and runs it.
#   benches/peers/run.sh [compare|crosscheck|all] [options for the script]
# compare (the default): compare.py, writes benches/peers/RESULTS.md and results.json.
# crosscheck: crosscheck.py, exits non-zero on a mismatch.
# The environment comes from setup.sh (run it first). CARGO_TARGET_DIR is honoured.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
vpy="$here/.venv/bin/python"
[[ -x "$vpy" ]] || { echo "run.sh: $here/.venv missing: run benches/peers/setup.sh first" >&2; exit 1; }

what="${1:-compare}"
[[ $# -gt 0 ]] && shift

(cd "$repo" && cargo build --release --quiet -p spinal-kernel --example peer_net --example peer_spec)

case "$what" in
  compare) exec "$vpy" "$here/compare.py" "$@" ;;
  crosscheck) exec "$vpy" "$here/crosscheck.py" "$@" ;;
  all) "$vpy" "$here/crosscheck.py" && exec "$vpy" "$here/compare.py" "$@" ;;
  *) echo "run.sh: unknown command '$what' (compare, crosscheck or all)" >&2; exit 2 ;;
esac
