add_executable(gyrocal main.cpp cli.cpp cmd_simulate.cpp cmd_compensate.cpp cmd_fit.cpp cmd_plan.cpp cmd_allan.cpp allan_plot.cpp cmd_accept.cpp cmd_export.cpp cmd_report.cpp svg_plot.cpp)
target_link_libraries(gyrocal PRIVATE gyrocal::calib gyrocal::estimators Boost::program_options gyrocal_warnings)
