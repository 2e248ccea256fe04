"""Offline datasets: the in-memory container every learner reads (``offline_data``, imports nothing
of the project), collection by a batched behaviour controller (``collection``) and Minari storage
(``minari_io``). Imports only ``sim`` and the foundation."""

RESULT_NEUTRAL = True  # a folder's docstring; its modules decide results (see cache.code_version)
