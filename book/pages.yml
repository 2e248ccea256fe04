# The executed pages of the book, in order: each entry runs one source notebook with papermill
# into generated/<output>.ipynb (its parameters are added to `profile`, which comes from make).
- notebook: notebooks/01_system_model.ipynb
  output: 01_system_model
- notebook: notebooks/02_behaviour_policies.ipynb
  output: 02_behaviour_policies
- notebook: notebooks/03_offline_comparison.ipynb
  output: 03_offline_comparison
- notebook: notebooks/04_system_settings.ipynb
  output: 04_system_settings_n_devices
  title: "Energy efficiency against the number of devices"
  parameters: {sweep: n_devices}
- notebook: notebooks/04_system_settings.ipynb
  output: 04_system_settings_d_max
  title: "Energy efficiency against the maximum data amount"
  parameters: {sweep: d_max}
- notebook: notebooks/04_system_settings.ipynb
  output: 04_system_settings_omega_max
  title: "Energy efficiency against the maximum azimuth angle"
  parameters: {sweep: omega_max}
- notebook: notebooks/04_system_settings.ipynb
  output: 04_system_settings_height
  title: "Energy efficiency against the flight height"
  parameters: {sweep: height}
- notebook: notebooks/05_dataset_quality.ipynb
  output: 05_dataset_quality
- notebook: notebooks/06_scheduler_comparison.ipynb
  output: 06_scheduler_comparison
- notebook: notebooks/07_lora_rank.ipynb
  output: 07_lora_rank
- notebook: notebooks/08_context_and_backbone.ipynb
  output: 08_context_and_backbone
- notebook: notebooks/09_claims.ipynb
  output: 09_claims
