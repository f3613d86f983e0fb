r"""One adapter module per outside solver (toppra, casadi fixed path, casadi free path,
ruckig).  Each imports its solver lazily, inside the functions that need it."""
