"""How many threads the BLAS of this process uses (OpenBLAS, as NumPy and SciPy load it).

A registration sums in another order on several BLAS threads, so that one pair matched on all
of them and the same pair in a worker on one would round apart (displacements 1e-4 of the
diagonal apart on average, 1 % at worst, on a 5-frame tube). Every registration therefore runs
on one thread (one_blas_thread, in match_pair: in this process or a worker of the pool): the
same to the bit wherever it runs. One thread is no slower on a pair (the horse pair: 1.0-1.2 s
either way; its sums are small, the closest-point queries take their own threads).
"""

from __future__ import annotations

from contextlib import contextmanager


def _openblas_libs() -> list:
    """Every OpenBLAS loaded in this process (ctypes handles; empty where none can be found)."""
    import ctypes

    try:
        with open("/proc/self/maps") as f:
            paths = {line.split()[-1] for line in f if "openblas" in line.lower() and ".so" in line}
    except OSError:
        return []
    libs = []
    for path in sorted(paths):
        try:
            libs.append(ctypes.CDLL(path))
        except OSError:
            continue
    return libs


_BLAS_NAMES = (("scipy_openblas_set_num_threads64_", "scipy_openblas_get_num_threads64_"),
               ("openblas_set_num_threads64_", "openblas_get_num_threads64_"),
               ("openblas_set_num_threads", "openblas_get_num_threads"))


def blas_threads(n: int | None = None) -> list:
    """Set every OpenBLAS loaded in this process to n threads (best effort); returns, for each,
    its setter and the count it had (what one_blas_thread puts back). None: only read them."""
    before = []
    for lib in _openblas_libs():
        for set_name, get_name in _BLAS_NAMES:
            set_fn, get_fn = getattr(lib, set_name, None), getattr(lib, get_name, None)
            if set_fn is not None and get_fn is not None:
                before.append((set_fn, int(get_fn())))
                if n is not None:
                    set_fn(n)
                break
    return before


@contextmanager
def one_blas_thread():
    """One BLAS thread within, and the counts as they were after (nested: the inner one puts
    back one)."""
    before = blas_threads(1)
    try:
        yield
    finally:
        for set_fn, n in before:
            set_fn(n)
