# app/bench/: the scenario benchmark behind `sm7sim bench`: the fixed suite measured (measure.cpp),
# gated against a committed baseline (gate.cpp) and run as the command (suite.cpp).
sm7_add_library(sm7_bench FOLDER app/bench DEPENDS sm7_rig sm7_scenario sm7_infra)
