# Jupyter Book 1.x configuration. Notebooks are executed by papermill (scripts/build_book.py)
# into generated/; the book build only renders them.
title: "LLM-CRDT for UAV data collection: a reproducible book"
author: uavdc
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [".venv/*", "_build/*", "tests/*", ".cache/*", "notebooks/*", "**.ipynb_checkpoints",
                   "README.md", ".pytest_cache/*", "benchmarks/*", "scripts/*", "uavdc_core/*"]
execute:
  execute_notebooks: "off"
html:
  use_repository_button: false
  home_page_in_navbar: true
sphinx:
  extra_extensions:
    - sphinx-mathjax-offline
    - sphinx_design           # the verdict badges and the chapter cards
  config:
    html_show_copyright: false
    nb_render_markdown_format: myst   # tables printed by the notebooks (text/markdown) render as tables
    suppress_warnings: ["mystnb.unknown_mime_type"]
parse:
  myst_enable_extensions: ["dollarmath", "amsmath", "colon_fence", "deflist"]
