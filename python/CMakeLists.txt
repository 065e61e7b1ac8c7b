# The handflow Python module (pybind11): build/python/handflow/ is an importable package
# (PYTHONPATH=build/python), and `cmake --install` puts it where Debian's python3 looks:
# <prefix>/lib/python3.11/dist-packages/handflow/ (on its path for the prefixes /usr/local, the
# default, and /usr), with the engine library beside the module.
set(HANDFLOW_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "the built Python package's parent")
set(HANDFLOW_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "Where `cmake --install` puts the handflow package, relative to the prefix")

pybind11_add_module(handflow_python MODULE NO_EXTRAS
  src/convert.cpp
  src/module.cpp
  src/node_runner_py.cpp
  src/py_node.cpp
  src/run.cpp
)
target_link_libraries(handflow_python PRIVATE handflow_builtin)
target_include_directories(handflow_python PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(handflow_python PROPERTIES
  OUTPUT_NAME _handflow
  LIBRARY_OUTPUT_DIRECTORY ${HANDFLOW_PYTHON_DIR}/handflow
  INSTALL_RPATH "$ORIGIN")

set(python_files __init__.py __init__.pyi py.typed)
foreach(f ${python_files})
  configure_file(handflow/${f} ${HANDFLOW_PYTHON_DIR}/handflow/${f} COPYONLY)
endforeach()
list(TRANSFORM python_files PREPEND handflow/)

install(TARGETS handflow_python LIBRARY DESTINATION ${HANDFLOW_PYTHON_INSTALL_DIR}/handflow)
install(TARGETS handflow_core LIBRARY DESTINATION ${HANDFLOW_PYTHON_INSTALL_DIR}/handflow)
install(FILES ${python_files} DESTINATION ${HANDFLOW_PYTHON_INSTALL_DIR}/handflow)

# tests/python/test_*.py, one ctest each, by Debian's python3 with this build's package first on
# the path. From the project root, like the C++ tests.
if(HANDFLOW_BUILD_TESTS)
  file(GLOB python_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  foreach(t ${python_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${HANDFLOW_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1"
      TIMEOUT 900)
  endforeach()
endif()
