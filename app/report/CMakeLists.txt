# app/report/: what run and paper write: result.json, steps.csv, the paper's summary, the figures'
# data, and the figure scripts (python/sm7_figures) run on them.
sm7_add_library(sm7_report FOLDER app/report DEPENDS sm7_rig sm7_scenario sm7_infra
                LIBS opencv_imgproc opencv_videoio PACKAGE report)
