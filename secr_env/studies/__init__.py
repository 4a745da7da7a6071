"""Design studies: sweeps of robot and task settings over cells, run locally or on Ray.

* :mod:`secr_env.studies.cells`: what one cell runs (a grasp episode with the contact-closed
  wrap, or a curl), as a pure function of the cell's inputs (deterministic per seed);
* :mod:`secr_env.studies.sweep`: the sweep configuration, its cells, the engines (``local``
  in-process, ``ray`` local or on a cluster), the streamed results, resume and the table;
* :mod:`secr_env.studies.figures`: envelope, payload and curl-order figures from a table.

``secr-env sweep CONFIG.yaml --out DIR`` is the command line.
"""

from secr_env.studies.cells import STUDIES
from secr_env.studies.sweep import SweepConfig, load_config, run_sweep

__all__ = ["STUDIES", "SweepConfig", "load_config", "run_sweep"]
