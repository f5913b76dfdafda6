# app/: everything a user touches, one folder and one library per job (docs/architecture.md).
add_subdirectory(infra)     # errors, process pool, progress, staged output, JSON and PNG helpers
add_subdirectory(plugin)    # method plug-ins loaded at run time
add_subdirectory(scenario)  # scenario and dataset-spec files, the paper's conditions
add_subdirectory(rig)       # the controller's interfaces implemented on the simulator; trials
add_subdirectory(report)    # result files and figures of run and paper
add_subdirectory(dataset)   # labelled occlusion datasets
add_subdirectory(sweep)     # studies over a scenario's keys (sweep, sweep-merge)
add_subdirectory(bench)     # the scenario benchmark and its gate (bench)
add_subdirectory(cli)       # the sm7sim program: every command above
