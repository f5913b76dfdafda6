# app/report/: what run and paper write: result.json, steps.csv, the paper's summary, the figures'
# data, and the figure scripts (python/sm7_figures) run on them.
sm7_add_library(sm7_report FOLDER app/report DEPENDS sm7_rig sm7_scenario sm7_infra)
# The source tree's scripts, the last place the program looks for them (figure_scripts.hpp).
target_compile_definitions(sm7_report PRIVATE SM7_SOURCE_PYTHON_DIR="${SM7_PYTHON_DIR}")
