# gyrocal::fleet: the registry of units, lots and calibrations (SQLite) and
# the fleet's statistics. Above io/ (it reads spec files through it) and
# estimators/, below cli/.
find_package(SQLite3 REQUIRED)
gyrocal_library(fleet
  SOURCES sqlite_db.cpp spec_record.cpp registry.cpp statistics.cpp lot.cpp history.cpp
  INTERNAL_HEADERS sqlite_db.h)
target_link_libraries(gyrocal_fleet PUBLIC gyrocal::io gyrocal::calib nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 yaml-cpp)
