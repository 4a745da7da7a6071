"""The shipped rl-zoo3 hyper-parameter files as Python modules, for the zoo's ``--conf-file``.

``python -m rl_zoo3.train --conf-file secr_env.hyperparams.ppo`` imports
``secr_env.hyperparams.ppo`` and reads its ``hyperparams`` attribute: the shipped ``ppo.yml``
(found wherever the package is installed). Each access loads the file afresh, because the zoo
updates the entry it takes in place.
"""
