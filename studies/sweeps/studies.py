r"""Deprecated alias: the registry is :mod:`studies.sweeps.registry`, each study its module.

Kept only until ``tests/planning`` stops importing ``_random_space`` from here; delete it
then.
"""

from studies.sweeps.random_tasks import space as _random_space
from studies.sweeps.registry import STUDIES

__all__ = ["STUDIES", "_random_space"]
