# The gyrocal program: one file per subcommand, each parsing its options and
# calling the libraries.
add_executable(gyrocal main.cpp cli.cpp cmd_simulate.cpp cmd_compensate.cpp cmd_fit.cpp triad_commands.cpp imu_commands.cpp cmd_plan.cpp cmd_plan_design.cpp
  cmd_allan.cpp cmd_accept.cpp cmd_import.cpp cmd_export.cpp cmd_report.cpp
  cmd_fleet.cpp cmd_fleet_list.cpp cmd_fleet_history.cpp cmd_fleet_lot.cpp cmd_fleet_calibrate.cpp cmd_fleet_chart.cpp
  cmd_fleet_init.cpp fleet_pages.cpp fleet_options.cpp)
target_link_libraries(gyrocal PRIVATE gyrocal::pipeline gyrocal::fleet gyrocal::report gyrocal::estimators gyrocal::io gyrocal::calib
  Boost::program_options gyrocal_version gyrocal_warnings)
gyrocal_precompile(gyrocal <boost/program_options.hpp>)
install(TARGETS gyrocal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
