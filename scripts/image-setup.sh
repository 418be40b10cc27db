#!/usr/bin/env sh
# The Docker image's build steps, kept in one script (no Docker engine runs on the
# development machines; tests/server/test_image.py runs this script in a clean venv).
# Usage: scripts/image-setup.sh PYTHON CACHE_DIR
#   installs the project (no dev tools) with PYTHON's pip and compiles the Numba
#   kernels into CACHE_DIR, which the serving user must be able to write.
set -eu
PY=${1:-python3}
CACHE=${2:-/var/cache/sph1d-numba}
cd "$(dirname "$0")/.."
"$PY" -m pip install --no-cache-dir --quiet ".[app]"
mkdir -p "$CACHE"
# Numba keys its cache by source file: compile for the files the server imports.
# app/explorer.py puts this folder first on sys.path, and so does `python -c` here.
NUMBA_CACHE_DIR="$CACHE" "$PY" -c "import solver; solver.warm_up(); print('numba cache warmed in', '$CACHE', 'for', solver.__file__)"
