# The Python package `magnav` (pybind11): the C++ module _magnav and the package around it,
# laid out in build/python/magnav/ so that PYTHONPATH=build/python imports it, and installed
# with `cmake --install build --component python --prefix VENV` into VENV's site-packages.
pybind11_add_module(_magnav MODULE module.cpp analyze_options.cpp)
target_link_libraries(_magnav PRIVATE magnav_experiments magnav_reporting)
target_include_directories(_magnav PRIVATE ${PROJECT_SOURCE_DIR})
magnav_warnings(_magnav)
set_target_properties(_magnav PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/magnav)
# Copied at configure time; an edit to it re-runs the configure step on the next build.
configure_file(magnav/__init__.py ${PROJECT_BINARY_DIR}/python/magnav/__init__.py COPYONLY)
set(MAGNAV_PYTHON_SITE "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages" CACHE STRING
    "where the package goes under the install prefix (a venv's site-packages by default)")
install(TARGETS _magnav LIBRARY DESTINATION ${MAGNAV_PYTHON_SITE}/magnav COMPONENT python)
install(FILES magnav/__init__.py DESTINATION ${MAGNAV_PYTHON_SITE}/magnav COMPONENT python)
