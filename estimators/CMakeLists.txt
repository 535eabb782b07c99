add_library(gyrocal_estimators allan.cpp fit.cpp fit_report.cpp noise_fit.cpp noise_model.cpp)
add_library(gyrocal::estimators ALIAS gyrocal_estimators)
target_compile_features(gyrocal_estimators PUBLIC cxx_std_17)
# residuals.h (used by tests) exposes Ceres types, so Ceres is PUBLIC.
target_link_libraries(gyrocal_estimators PUBLIC gyrocal::calib Ceres::ceres PRIVATE gyrocal_warnings)
