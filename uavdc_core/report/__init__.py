"""What the book shows: the paper's reported numbers (``paper``), the results files (``results``),
the claims and their verdicts (``claims``), the figures' style (``plotting``) and page helpers
(``pages``)."""

RESULT_NEUTRAL = True  # a folder's docstring; its modules decide results (see cache.code_version)
