# The executed pages of the book: each entry runs one source notebook with papermill into
# generated/<output>.ipynb (parameters are added to the page's own; `profile` comes from make).
- notebook: notebooks/01_system_model.ipynb
  output: 01_system_model
