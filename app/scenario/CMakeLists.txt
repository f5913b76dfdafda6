# app/scenario/: what the user's files say: scenarios and dataset specs read strictly from YAML,
# the samples CSV, and the paper's conditions built on a base scenario.
sm7_add_library(sm7_scenario FOLDER app/scenario
                DEPENDS sm7_plugin sm7_infra sm7_sim sm7_controller sm7_vision LIBS yaml-cpp
                PACKAGE scenario)
