"""The paper's Section II-III as code: Table I (``config``), the channel and propulsion models
(``physics``), the optimal RB allocation of Algorithm 1 (``allocator``), the MDP (``env``), reference
policies and the ceiling (``policies``), and the one episode loop every number comes from
(``evaluation``). Imports nothing above it."""

RESULT_NEUTRAL = True  # a folder's docstring; its modules decide results (see cache.code_version)
