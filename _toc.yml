format: jb-book
root: book/intro
chapters:
  - file: generated/01_system_model
  - file: generated/reproducibility
