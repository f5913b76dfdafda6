# app/sweep/: studies over a scenario's keys: the sweep spec, key paths into a scenario's YAML tree,
# a point as a scenario, its trials through the rig's trial pool, the folder (resume, shards,
# merge) and its reports; the sweep and sweep-merge commands.
sm7_add_library(sm7_sweep FOLDER app/sweep DEPENDS sm7_report sm7_rig sm7_scenario sm7_infra)
