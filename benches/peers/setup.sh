#!/usr/bin/env bash
# Creates benches/peers/.venv and installs the peer simulators at pinned versions.
# Idempotent: an existing environment with the right versions is left as it is.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="$here/.venv"
python="${PYTHON:-python3}"

# Pinned versions. brian2 2.9.0 fails to import with numpy >= 2.3 (np.ndarray.ptp is gone),
# hence numpy 2.2.6.
pins=(
  "nest-simulator==3.10.0"
  "brian2==2.9.0"
  "numpy==2.2.6"
)

die() { echo "setup.sh: error: $*" >&2; exit 1; }

command -v "$python" >/dev/null 2>&1 || die "'$python' not found (set PYTHON=/path/to/python3.11)"
"$python" -c 'import sys; sys.exit(0 if sys.version_info >= (3, 9) else 1)' \
  || die "$python is $("$python" -V 2>&1); Python >= 3.9 is needed"
command -v g++ >/dev/null 2>&1 || die "g++ not found: Brian2's C++ standalone mode and its Cython runtime need a C++ compiler"

if [[ ! -x "$venv/bin/python" ]]; then
  echo "setup.sh: creating $venv"
  "$python" -m venv "$venv" || die "could not create the virtual environment (is the venv module installed? apt: python3-venv)"
fi

vpy="$venv/bin/python"
if "$vpy" - "${pins[@]}" <<'PY' 2>/dev/null; then
import sys
from importlib.metadata import version, PackageNotFoundError
for pin in sys.argv[1:]:
    name, want = pin.split("==")
    try:
        if version(name) != want:
            sys.exit(1)
    except PackageNotFoundError:
        sys.exit(1)
PY
  echo "setup.sh: $venv already has ${pins[*]}"
else
  echo "setup.sh: installing ${pins[*]}"
  "$vpy" -m pip install --quiet --upgrade pip || die "pip upgrade failed (is PyPI reachable?)"
  "$vpy" -m pip install --quiet "${pins[@]}" || die "pip install failed (is PyPI reachable?)"
fi

# Import check: both simulators must load in this environment.
"$vpy" - <<'PY' || die "import check failed (see the message above)"
import os
os.environ.setdefault("PYNEST_QUIET", "1")
import numpy, brian2, nest
print(f"setup.sh: ok: numpy {numpy.__version__}, brian2 {brian2.__version__}, nest {nest.__version__}")
PY
