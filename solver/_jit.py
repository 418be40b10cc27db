"""The one place that decides how the solver's Numba kernels are compiled.

- ``nogil=True``: the kernels run in a background thread of the Panel server;
  holding the GIL for a whole chunk of steps would freeze every session.
- ``cache=True``: a warm cache turns a 5-10 s first compile into ~0.5 s.
  Numba writes the cache next to the sources or into ``NUMBA_CACHE_DIR``;
  a read-only deployment (the Docker image) must set that variable to a
  writable folder, else Numba warns and recompiles in every process.
- ``error_model="numpy"``: division by zero gives inf/nan instead of raising,
  so the stability check after each step sees it and reports where it started.
- ``fastmath`` without ``nnan``/``ninf``: contraction to FMA, reciprocal and
  reassociation make the pair loop ~10% faster (16.2 -> 14.7 ns per pair
  measured); the full ``fastmath=True`` would let LLVM assume no NaN or inf
  and blind that stability check.
"""

import numba

FASTMATH = {"contract", "arcp", "nsz", "afn", "reassoc"}

jit = numba.njit(nogil=True, cache=True, error_model="numpy", fastmath=FASTMATH)
