add_library(gyrocal_estimators allan.cpp residuals.cpp)
add_library(gyrocal::estimators ALIAS gyrocal_estimators)
target_compile_features(gyrocal_estimators PUBLIC cxx_std_17)
# residuals.h exposes Ceres types, so Ceres is PUBLIC until the fit hides them.
target_link_libraries(gyrocal_estimators PUBLIC gyrocal::calib Ceres::ceres PRIVATE gyrocal_warnings)
