"""The learners: shared networks, the SAC/TD3 behaviour agents (``agents``), the MLP baselines BC,
TD3+BC and SAC-N (``baselines``), the LLM backbones, the decision transformer (``dt``) and DT,
LLM-DT and LLM-CRDT training (``crdt``, Algorithms 2 and 3). Each exposes
``train_job(method, config, inputs, folder)`` and ``load_job(folder, checkpoint)``."""

RESULT_NEUTRAL = True  # a folder's docstring; its modules decide results (see cache.code_version)
