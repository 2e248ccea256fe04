"""From profiles to cached results, in layers: the offline datasets of a profile (``datasets``), what
a job is and its keys (``registry``), the job graph and its executors (``jobgraph``), training and
evaluation of jobs (``experiments``), the critics' evidence (``critic``), the studies' points
(``studies``), the book's graph (``jobs``) and the ``uavdc`` command (``cli``)."""

RESULT_NEUTRAL = True  # a folder's docstring; its modules decide results (see cache.code_version)
