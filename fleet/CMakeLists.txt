# gyrocal::fleet: the registry of units, lots and calibrations (SQLite, or a
# PostgreSQL server through libpqxx) and the fleet's statistics. Above io/
# (it reads spec files through it) and estimators/, below cli/.
find_package(SQLite3 REQUIRED)
# PostgreSQL where libpqxx is found (Debian libpqxx-dev); without it a
# postgresql:// URL is refused by name.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PQXX QUIET libpqxx)
endif()
set(fleet_sources sqlite_database.cpp spec_record.cpp registry.cpp statistics.cpp lot.cpp history.cpp chart.cpp)
if(PQXX_FOUND)
  list(APPEND fleet_sources postgres_database.cpp)
else()
  message(STATUS "gyrocal: libpqxx not found; the fleet registry is SQLite only")
  list(APPEND fleet_sources no_postgres.cpp)
endif()
gyrocal_library(fleet SOURCES ${fleet_sources} INTERNAL_HEADERS database.h PRECOMPILE <nlohmann/json.hpp> <yaml-cpp/yaml.h>)
target_link_libraries(gyrocal_fleet PUBLIC gyrocal::io gyrocal::calib nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 yaml-cpp gyrocal_version)
if(PQXX_FOUND)
  # By name, so that the installed package needs no pkg-config module.
  target_include_directories(gyrocal_fleet PRIVATE ${PQXX_INCLUDE_DIRS})
  target_link_libraries(gyrocal_fleet PRIVATE ${PQXX_LIBRARIES})
endif()
