# The Python package `biped`: the extension _biped (pybind11) and the pure-Python
# modules beside it in build/python/biped/, importable with PYTHONPATH=build/python;
# `cmake --install` puts the same package under the prefix's Python path.
if(NOT DEFINED Python3_EXECUTABLE)
  # The interpreter of the Debian packages install-deps.sh installs (python3-numpy,
  # python3-pytest), unless the first python3 on PATH has numpy and pytest too.
  find_program(BIPED_PATH_PYTHON3 python3)
  execute_process(COMMAND ${BIPED_PATH_PYTHON3} -c "import numpy, pytest"
                  RESULT_VARIABLE biped_py_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT biped_py_rc EQUAL 0 AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 REQUIRED CONFIG)

set(BIPED_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/biped)
# NO_EXTRAS: no LTO (the static libraries are not LTO objects) and no stripping.
pybind11_add_module(_biped MODULE NO_EXTRAS
  src/module.cc src/bind_model.cc src/bind_jobs.cc src/bind_env.cc)
target_link_libraries(_biped PRIVATE biped_all Threads::Threads)
target_include_directories(_biped PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Never NDEBUG next to Simbody (see the top-level CMakeLists.txt).
target_compile_options(_biped PRIVATE -UNDEBUG -Wall -Wextra -Wno-unused-parameter)
target_compile_definitions(_biped PRIVATE
  BIPED_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}"
  BIPED_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/biped")
set_target_properties(_biped PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${BIPED_PYTHON_DIR})

file(GLOB BIPED_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/biped/*.py)
foreach(f ${BIPED_PY_SOURCES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${BIPED_PYTHON_DIR}/${name} COPYONLY)
endforeach()

# lib/python3.X/dist-packages where the interpreter is Debian's (on its path for the
# prefix /usr/local), else lib/python3.X/site-packages.
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import site; print('dist-packages' if any(p.endswith('dist-packages') for p in site.getsitepackages()) else 'site-packages')"
  OUTPUT_VARIABLE biped_py_site OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT biped_py_site)
  set(biped_py_site site-packages)
endif()
set(BIPED_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${biped_py_site}"
    CACHE STRING "Where cmake --install puts the biped Python package (relative to the prefix)")
install(TARGETS _biped LIBRARY DESTINATION ${BIPED_PYTHON_INSTALL_DIR}/biped)
install(FILES ${BIPED_PY_SOURCES} DESTINATION ${BIPED_PYTHON_INSTALL_DIR}/biped)

# pytest over python/tests from the source root (the tests compare with the CLI's files).
add_test(NAME PythonBindings
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(PythonBindings PROPERTIES TIMEOUT 600 ENVIRONMENT
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${CMAKE_CURRENT_SOURCE_DIR}/tests;PYTHONDONTWRITEBYTECODE=1;BIPED_EXE=$<TARGET_FILE:biped>;BIPED_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# The installed package: cmake --install to a temporary prefix, imported from there.
add_test(NAME InstallPython
         COMMAND ${PROJECT_SOURCE_DIR}/tests/install/install_python.sh ${PROJECT_BINARY_DIR} ${Python3_EXECUTABLE})
set_tests_properties(InstallPython PROPERTIES TIMEOUT 300)
