"""The one place that decides how the solver's Numba kernels are compiled.

- ``nogil=True``: the kernels run in a background thread of the Panel server;
  holding the GIL for a whole chunk of steps would freeze every session.
- ``cache=True``: a warm cache turns a 5-10 s first compile into ~0.5 s.
  Numba writes the cache next to the sources or into ``NUMBA_CACHE_DIR``;
  a read-only deployment (the Docker image) must set that variable to a
  writable folder, else Numba warns and recompiles in every process.
- One cache folder per version of the solver's sources: Numba checks only
  the timestamp of the file that defines a function, so the cached leapfrog
  (integrate.py) kept an old pair loop inlined after rates.py changed. With
  ``NUMBA_CACHE_DIR`` set (``make`` and the image set it), the cache goes
  into a subfolder named by a hash of solver/*.py.
- ``error_model="numpy"``: division by zero gives inf/nan instead of raising,
  so the stability check after each step sees it and reports where it
  started; it also lets LLVM vectorise loops with divisions (the Python
  model adds a zero-division branch to each).
- ``fastmath`` without ``nnan``/``ninf``: contraction to FMA, reciprocal and
  reassociation make the pair loop ~10% faster (16.2 -> 14.7 ns per pair
  measured on the scalar loop); the full ``fastmath=True`` would let LLVM
  assume no NaN or inf and blind that stability check.
"""

import hashlib
import os
from pathlib import Path

import numba


def _sources_hash():
    digest = hashlib.sha256()
    for path in sorted(Path(__file__).parent.glob("*.py")):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


if numba.config.CACHE_DIR and not os.path.basename(numba.config.CACHE_DIR).startswith("sph1d-"):
    numba.config.CACHE_DIR = os.path.join(numba.config.CACHE_DIR, "sph1d-" + _sources_hash())

FASTMATH = {"contract", "arcp", "nsz", "afn", "reassoc"}

jit = numba.njit(nogil=True, cache=True, error_model="numpy", fastmath=FASTMATH)
#: the same, inlined into its callers by Numba itself (a function that returns from
#: several branches keeps LLVM from vectorising the loop that calls it otherwise)
inline_jit = numba.njit(nogil=True, cache=True, error_model="numpy", fastmath=FASTMATH, inline="always")
