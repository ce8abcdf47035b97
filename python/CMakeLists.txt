# The Python module `bmds` (pybind11 and numpy from Debian): loading demonstrations, training,
# evaluating through the runtime's evaluator over the packed model, the model file, code
# generation; the same C++ the `bmds` tool runs, with its messages as Python exceptions.
# docs/python.md. Offline code: may allocate and throw.
#
# Debian's interpreter: pybind11, numpy, pytest and matplotlib are Debian packages
# (scripts/setup) that only /usr/bin/python3 sees; a python3 earlier on PATH (pyenv, a venv)
# usually lacks them. -DPython3_EXECUTABLE=... picks another one.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the bmds module")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 2.6 CONFIG REQUIRED)

# The module links the project's static libraries into a shared object.
set_target_properties(bmds_model bmds_demonstrations bmds_trainer bmds_codegen bmds_train_options
                      PROPERTIES POSITION_INDEPENDENT_CODE ON)
pybind11_add_module(bmds_python MODULE NO_EXTRAS  # no LTO: compiled as the rest of the project
  src/module.cpp
  src/demonstrations.cpp
  src/model.cpp
  src/train.cpp
)
# BMDS_PYTHON_VERSION: the interpreter the module is built for (the Debian package's Depends).
# BUILD_WITH_INSTALL_RPATH: the module needs no run path (its libraries are the system's), so
# the installed file is the built one.
set_target_properties(bmds_python PROPERTIES OUTPUT_NAME bmds BUILD_WITH_INSTALL_RPATH ON
                      BMDS_PYTHON_VERSION "${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}")
target_link_libraries(bmds_python PRIVATE bmds_train_options bmds::trainer bmds::codegen bmds::model
                                          bmds::warnings)
target_compile_definitions(bmds_python PRIVATE BMDS_VERSION_STRING="${PROJECT_VERSION}")

if(BMDS_BUILD_TESTS)
  # pytest on the module of this build; -p no:cacheprovider and PYTHONDONTWRITEBYTECODE keep
  # the source tree clean. The tests that read the LASA dataset run apart and report a skip
  # (pytest -rs prints SKIPPED) as ctest's skip, never as a pass; where CI is set they fail
  # (tests/conftest.py).
  # BMDS_CXX, BMDS_EIGEN_INCLUDE: a test compiles a header the module wrote.
  get_target_property(_eigen Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(_env "PYTHONPATH=$<TARGET_FILE_DIR:bmds_python>;PYTHONDONTWRITEBYTECODE=1;BMDS_EXECUTABLE=$<TARGET_FILE:bmds>;BMDS_SOURCE_DIR=${PROJECT_SOURCE_DIR};BMDS_LASA_DIR_DEFAULT=${BMDS_LASA_DIR};MPLBACKEND=Agg;BMDS_CXX=${CMAKE_CXX_COMPILER};BMDS_EIGEN_INCLUDE=${_eigen}")
  set(_pytest ${Python3_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  add_test(NAME python_module_pytest COMMAND ${_pytest} -m "not lasa")
  add_test(NAME python_module_pytest_lasa COMMAND ${_pytest} -m lasa)
  set_tests_properties(python_module_pytest python_module_pytest_lasa PROPERTIES
    ENVIRONMENT "${_env}" TIMEOUT 600 SKIP_REGULAR_EXPRESSION "SKIPPED \\[")
  set_tests_properties(python_module_pytest PROPERTIES LABELS python)
  set_tests_properties(python_module_pytest_lasa PROPERTIES LABELS "python;lasa")
endif()
