# gyrocal::pipeline: a calibration run, a plan check, a simulation and an import from
# files, the dispatch on the sensor kind that the program and Python share
# (one gyro, a triad, an IMU without a table). Above io/ (the files) and
# estimators/ (the fits), below cli/ and python/.
gyrocal_library(pipeline SOURCES fit_files.cpp import_files.cpp plan_check_files.cpp plan_design_files.cpp
                 simulate_files.cpp)
target_link_libraries(gyrocal_pipeline PUBLIC gyrocal::io gyrocal::estimators gyrocal::calib)
