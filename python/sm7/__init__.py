"""The SM7 vision-control testbed from Python (docs/python.md).

The calls are those of the compiled extension sm7._sm7, re-exported here: scenarios, the simulated
cell (moves through physics, renders, ground truth, segmentation), tag detection, the camera fit and
whole trials, over the same libraries as sm7sim; methods written in Python (sm7.Method) run beside
the built-in ones through sm7.run and sm7.compare. `import sm7.dask` adds running trials, dataset
shards and sweep shards on a dask.distributed client; `import sm7` alone needs no Dask.
"""
from sm7 import _sm7
from sm7._sm7 import *  # noqa: F401,F403 (the extension's calls are the package's)

from sm7.method import Method  # noqa: F401
from sm7.trials import compare, run  # noqa: F401 (over the extension's run: the same, and more)

__version__ = _sm7.__version__

# The classes say they are sm7's (repr, help, pickling errors), as before the package existed.
for _name in ("Scenario", "Cell"):
    getattr(_sm7, _name).__module__ = "sm7"
del _name
