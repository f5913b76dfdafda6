# app/rig/: the adapter that closes the loop: controller/interfaces.hpp implemented on the
# simulator (SimArm, SimRig), one trial, and trials in worker processes.
sm7_add_library(sm7_rig FOLDER app/rig
                DEPENDS sm7_scenario sm7_infra sm7_sim sm7_controller sm7_vision sm7_core
                PACKAGE rig)
