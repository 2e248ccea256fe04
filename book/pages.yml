# The pages of the book, in order: the one list that the build executes and that the table of
# contents (_toc.yml, written from it by scripts/build_book.py) follows. Each entry with a notebook
# runs it with papermill into generated/<output>.ipynb (its parameters are added to `profile`, which
# comes from make); an entry without one is a page the build writes itself. `part` is the caption
# of the part of the book the page opens or continues.
- notebook: notebooks/01_system_model.ipynb
  output: 01_system_model
  part: "The system and the data"
- notebook: notebooks/02_behaviour_policies.ipynb
  output: 02_behaviour_policies
  part: "The system and the data"
- notebook: notebooks/03_offline_comparison.ipynb
  output: 03_offline_comparison
  part: "The decision transformers"
- notebook: notebooks/04_system_settings.ipynb
  output: 04_system_settings_n_devices
  part: "Section V, figure by figure"
  title: "Energy efficiency against the number of devices"
  parameters: {sweep: n_devices}
- notebook: notebooks/04_system_settings.ipynb
  output: 04_system_settings_d_max
  part: "Section V, figure by figure"
  title: "Energy efficiency against the maximum data amount"
  parameters: {sweep: d_max}
- notebook: notebooks/04_system_settings.ipynb
  output: 04_system_settings_omega_max
  part: "Section V, figure by figure"
  title: "Energy efficiency against the maximum azimuth angle"
  parameters: {sweep: omega_max}
- notebook: notebooks/04_system_settings.ipynb
  output: 04_system_settings_height
  part: "Section V, figure by figure"
  title: "Energy efficiency against the flight height"
  parameters: {sweep: height}
- notebook: notebooks/05_dataset_quality.ipynb
  output: 05_dataset_quality
  part: "Section V, figure by figure"
- notebook: notebooks/06_scheduler_comparison.ipynb
  output: 06_scheduler_comparison
  part: "Section V, figure by figure"
- notebook: notebooks/07_lora_rank.ipynb
  output: 07_lora_rank
  part: "Section V, figure by figure"
- notebook: notebooks/08_context_and_backbone.ipynb
  output: 08_context_and_backbone
  part: "Section V, figure by figure"
- notebook: notebooks/09_claims.ipynb
  output: 09_claims
  part: "Verdict"
- output: reproducibility
  part: "Verdict"
