#!/usr/bin/env sh
# The Docker image's build steps, kept in one script (no Docker engine runs on the
# development machines). Usage: scripts/image-setup.sh PYTHON CACHE_DIR
#   installs the project (no dev tools) with PYTHON's pip and compiles the Numba
#   kernels into CACHE_DIR, which the serving user must be able to write.
set -eu
PY=${1:-python3}
CACHE=${2:-/var/cache/sph1d-numba}
"$PY" -m pip install --no-cache-dir .
mkdir -p "$CACHE"
NUMBA_CACHE_DIR="$CACHE" "$PY" -c "import solver; solver.warm_up(); print('numba cache warmed in', '$CACHE')"
