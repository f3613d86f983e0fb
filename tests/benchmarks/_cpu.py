r"""CPU time of benchmarked calls (time.process_time: less affected than wall time by the
load of the shared 2-core machine)."""

import time


def cpu_recorded(f, *args, **kwargs):
    r"""``(call, cpu)``: ``call()`` runs ``f(*args, **kwargs)`` and appends its CPU time [s]
    to the list ``cpu``."""
    cpu = []

    def call():
        c0 = time.process_time()
        out = f(*args, **kwargs)
        cpu.append(time.process_time() - c0)
        return out

    return call, cpu
