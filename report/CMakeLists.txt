# gyrocal::report: what people read. The spec sheet (HTML with SVG charts),
# the acceptance report, the console parameter table, the Allan plot, and
# the exports for other tools (Kalibr, MATLAB).
gyrocal_library(report PRECOMPILE <nlohmann/json.hpp> SOURCES
  acceptance_report.cpp
  allan_plot.cpp
  escape.cpp
  export.cpp
  fit_summary.cpp
  import_plot.cpp
  import_summary.cpp
  imu_table.cpp
  noise_table.cpp
  parameter_table.cpp
  triad_table.cpp
  triad_export.cpp
  plan_check_table.cpp
  plan_design_report.cpp
  rounding.cpp
  spec_sheet.cpp
  svg_plot.cpp
  thermal_plots.cpp
)
target_link_libraries(gyrocal_report PUBLIC gyrocal::io gyrocal::estimators)
