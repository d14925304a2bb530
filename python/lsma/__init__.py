"""lsma: the lattice-spring model of Wang et al. (2020) from Python (docs/python.md).

The extension itself is lsma._lsma; this package sets OpenMP's wait policy before it loads
the OpenMP runtime, as `lsma run` does (docs/deck.md, "Running: threads, overrides, progress"):
idle threads wait passively unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set, because spinning
threads beside a busy process slow a run many times over. The runtime reads the policy once,
when it is loaded: if another module loaded it first, the policy is left alone (and
summary.json's wait_policy says "runtime default").
"""
import os as _os


def _passive_wait_by_default():
    if any(k in _os.environ for k in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "LSMA_WAIT_POLICY")):
        return
    try:
        with open("/proc/self/maps") as maps:
            if "libgomp" in maps.read():
                return  # loaded already: too late to choose its policy
    except OSError:
        return  # cannot tell: claim nothing
    _os.environ["OMP_WAIT_POLICY"] = "passive"
    _os.environ["LSMA_WAIT_POLICY"] = "passive"  # marks the policy as lsma's default


_passive_wait_by_default()

from ._lsma import *  # noqa: E402,F401,F403  (Deck, Simulation, the errors, set_threads, ...)
from ._lsma import __doc__, __version__  # noqa: E402,F401
