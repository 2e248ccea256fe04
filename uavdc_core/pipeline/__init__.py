"""From profiles to cached results: the offline datasets of a profile (``datasets``), the job
registry and the evaluations (``experiments``), the studies' points (``studies``), the job graph and
its executors (``jobs``) and the ``uavdc`` command (``cli``)."""

RESULT_NEUTRAL = True  # a folder's docstring; its modules decide results (see cache.code_version)
