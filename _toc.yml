# Written by scripts/build_book.py from book/pages.yml (edit that file, not this one).
format: jb-book
root: generated/intro
defaults:
  numbered: true   # chapters, figures and tables are numbered in the book's own sequence (3.2, ...)
parts:
- caption: The system and the data
  chapters:
  - file: generated/01_system_model
  - file: generated/02_behaviour_policies
- caption: The decision transformers
  chapters:
  - file: generated/03_offline_comparison
- caption: Section V, figure by figure
  chapters:
  - file: generated/04_system_settings_n_devices
  - file: generated/04_system_settings_d_max
  - file: generated/04_system_settings_omega_max
  - file: generated/04_system_settings_height
  - file: generated/05_dataset_quality
  - file: generated/06_scheduler_comparison
  - file: generated/07_lora_rank
  - file: generated/08_context_and_backbone
- caption: Verdict
  chapters:
  - file: generated/09_claims
  - file: generated/reproducibility
