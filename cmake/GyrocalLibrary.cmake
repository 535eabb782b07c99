# gyrocal_library(<folder> SOURCES ... [INTERNAL_HEADERS ...] [PRECOMPILE ...]): the library
# target gyrocal_<folder>
# with its alias gyrocal::<folder>, its headers installed under
# include/gyrocal/<folder> (all but the internal ones, which expose a private
# dependency or are shared by the library's own sources only), and its place
# in the export set. PRECOMPILE names the heavy
# outside headers its sources share, precompiled under GYROCAL_PCH.
function(gyrocal_library folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;INTERNAL_HEADERS;PRECOMPILE" ${ARGN})
  set(target gyrocal_${folder})
  add_library(${target} ${ARG_SOURCES})
  add_library(gyrocal::${folder} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${folder})
  target_compile_features(${target} PUBLIC cxx_std_17)
  # Headers are included by folder ("calib/model.h"). In the tree, the
  # include root is build/include, which holds a link to each library
  # folder and nothing else: tests/, bench/ and cli/ are not on the path.
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/include)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/include/${folder} SYMBOLIC)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${GYROCAL_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PRIVATE gyrocal_warnings)
  gyrocal_precompile(${target} ${ARG_PRECOMPILE})
  file(GLOB headers RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  if(ARG_INTERNAL_HEADERS)
    list(REMOVE_ITEM headers ${ARG_INTERNAL_HEADERS})
  endif()
  install(FILES ${headers} DESTINATION ${GYROCAL_INSTALL_INCLUDEDIR}/${folder})
  install(TARGETS ${target} EXPORT gyrocalTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# Precompiled headers, for a build from scratch (scripts/test): each source
# otherwise parses Eigen, Ceres, nlohmann/json and GoogleTest again, which is
# a third of the build. Off by default: ccache, which a developer's repeated
# builds rely on, does not cache a source built with one. Only outside,
# stable headers go in, so a source that forgets an include of the project's
# own still fails to build.
option(GYROCAL_PCH "Precompile the outside headers the sources share" OFF)
set(GYROCAL_PCH_COMMON <algorithm> <array> <cmath> <cstdint> <cstdio> <functional> <map> <memory>
  <optional> <sstream> <string> <vector> <Eigen/Core>)
function(gyrocal_precompile target)
  if(GYROCAL_PCH)
    target_precompile_headers(${target} PRIVATE ${GYROCAL_PCH_COMMON} ${ARGN})
  endif()
endfunction()
