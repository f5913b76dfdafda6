# app/plugin/: method plug-ins loaded at run time (dlopen) into the method registry; below
# app/scenario, since a scenario may name the plug-ins its method comes from.
sm7_add_library(sm7_plugin FOLDER app/plugin DEPENDS sm7_infra sm7_controller LIBS ${CMAKE_DL_LIBS}
                PACKAGE plugin)
