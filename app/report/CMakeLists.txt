# app/report/: what run and paper write: result.json, steps.csv, the paper's summary and figures.
sm7_add_library(sm7_report FOLDER app/report DEPENDS sm7_rig sm7_scenario sm7_infra
                LIBS opencv_core opencv_imgproc opencv_imgcodecs PACKAGE report)
