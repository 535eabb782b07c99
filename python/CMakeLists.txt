# The Python bindings: the package gyrocal (python/gyrocal/) around the
# compiled module gyrocal._gyrocal, built where pybind11 is found, into
# build/python/gyrocal (PYTHONPATH=build/python). Debian's Python: a
# python3 earlier on PATH may lack numpy.
if(EXISTS /usr/bin/python3 AND NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "gyrocal: pybind11 not found; the Python bindings are not built")
  return()
endif()
pybind11_add_module(_gyrocal bindings.cpp)
target_link_libraries(_gyrocal PRIVATE gyrocal::pipeline gyrocal::report gyrocal::estimators gyrocal::io gyrocal::calib gyrocal_warnings)
set(GYROCAL_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/gyrocal)
set_target_properties(_gyrocal PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GYROCAL_PYTHON_DIR})
foreach(f __init__.py __init__.pyi py.typed fleet.py)
  configure_file(gyrocal/${f} ${GYROCAL_PYTHON_DIR}/${f} COPYONLY)
endforeach()
set(GYROCAL_PYTHON_BUILT ON PARENT_SCOPE)
# cmake --install: into the prefix's site-packages.
execute_process(COMMAND ${Python_EXECUTABLE} -c
  "import sysconfig; p = sysconfig.get_path('platlib', vars={'platbase': '', 'base': ''}).lstrip('/'); print(p[6:] if p.startswith('local/') else p)"
  OUTPUT_VARIABLE GYROCAL_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
install(TARGETS _gyrocal LIBRARY DESTINATION ${GYROCAL_SITE}/gyrocal)
install(FILES gyrocal/__init__.py gyrocal/__init__.pyi gyrocal/py.typed gyrocal/fleet.py DESTINATION ${GYROCAL_SITE}/gyrocal)
