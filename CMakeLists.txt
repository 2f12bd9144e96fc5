# One project builds the core library, the Python extension tetraj._core, the C++ tests and the
# benchmark. pip (scikit-build-core) flips the options through pyproject.toml.
cmake_minimum_required(VERSION 3.19)

# The version is declared once, in pyproject.toml.
if(DEFINED SKBUILD_PROJECT_VERSION)
  set(TETRAJ_VERSION "${SKBUILD_PROJECT_VERSION}")
else()
  file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/pyproject.toml" _version_line REGEX "^version *= *\"[^\"]+\"")
  string(REGEX REPLACE "^version *= *\"([^\"]+)\".*" "\\1" TETRAJ_VERSION "${_version_line}")
endif()

project(tetraj VERSION ${TETRAJ_VERSION} LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(SKBUILD)
  set(_tetraj_default_python ON)
  set(_tetraj_default_dev OFF)
else()
  set(_tetraj_default_python OFF)
  set(_tetraj_default_dev ON)
endif()
option(TETRAJ_BUILD_PYTHON "Build the Python extension tetraj._core" ${_tetraj_default_python})
option(TETRAJ_BUILD_TESTS "Build the C++ tests (needs libgtest-dev)" ${_tetraj_default_dev})
option(TETRAJ_BUILD_BENCH "Build the benchmark executable" ${_tetraj_default_dev})
option(TETRAJ_PYTHON_INPLACE "Write the extension into python/tetraj (for development)" OFF)

# Sanitizers for the C++ tests and the core (e.g. -DTETRAJ_SANITIZE=address,undefined). Every finding is
# fatal (-fno-sanitize-recover=all). Meant for a plain build without the Python extension: an
# instrumented extension would need the sanitizer runtime preloaded into the interpreter.
set(TETRAJ_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list for the core and the C++ tests (e.g. address,undefined)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# ---- dependencies (Debian packages; nothing is fetched) ----
find_package(Eigen3 3.3 CONFIG QUIET)
if(NOT TARGET Eigen3::Eigen)
  message(FATAL_ERROR "Eigen3 >= 3.3 not found. On Debian/Ubuntu: sudo apt-get install libeigen3-dev")
endif()

find_package(orocos_kdl CONFIG QUIET)
if(NOT orocos_kdl_FOUND)
  message(FATAL_ERROR "Orocos KDL not found. On Debian/Ubuntu: sudo apt-get install liborocos-kdl-dev")
endif()
# Debian's KDL config sets only variables; orocos_kdl_LIBRARIES is the bare name "orocos-kdl".
if(NOT TARGET tetraj::kdl)
  find_library(TETRAJ_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl
               HINTS ${orocos_kdl_DIR}/../.. ${orocos_kdl_DIR}/../../..)
  find_path(TETRAJ_KDL_INCLUDE_DIR kdl/chain.hpp HINTS ${orocos_kdl_INCLUDE_DIRS} ${orocos_kdl_DIR}/../../../../include)
  if(NOT TETRAJ_KDL_LIBRARY OR NOT TETRAJ_KDL_INCLUDE_DIR)
    message(FATAL_ERROR "Orocos KDL library or headers not found. On Debian/Ubuntu: sudo apt-get install liborocos-kdl-dev")
  endif()
  add_library(tetraj::kdl UNKNOWN IMPORTED)
  set_target_properties(tetraj::kdl PROPERTIES IMPORTED_LOCATION "${TETRAJ_KDL_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${TETRAJ_KDL_INCLUDE_DIR}"
                        INTERFACE_LINK_LIBRARIES Eigen3::Eigen)
endif()

# URDF parsing: Debian's urdfdom (no ROS dependency; pulls console-bridge and tinyxml).
find_package(urdfdom CONFIG QUIET)
if(NOT TARGET urdfdom::urdfdom_model)
  message(FATAL_ERROR "urdfdom (URDF parser) not found. On Debian/Ubuntu: sudo apt-get install liburdfdom-dev")
endif()

find_package(Threads REQUIRED)

if(TETRAJ_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "TETRAJ_SANITIZE needs GCC or Clang (got ${CMAKE_CXX_COMPILER_ID})")
  endif()
  if(TETRAJ_BUILD_PYTHON)
    message(FATAL_ERROR "TETRAJ_SANITIZE is for the C++ tests: configure with -DTETRAJ_BUILD_PYTHON=OFF")
  endif()
  add_compile_options(-fsanitize=${TETRAJ_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${TETRAJ_SANITIZE})
endif()

# ---- core library ----
add_library(tetraj_core STATIC
  cpp/src/types.cpp
  cpp/src/robot.cpp
  cpp/src/urdf.cpp
  cpp/src/segment.cpp
  cpp/src/orientation.cpp
  cpp/src/path.cpp
  cpp/src/path_leads.cpp
  cpp/src/blend.cpp
  cpp/src/clothoid.cpp
  cpp/src/pose_path.cpp
  cpp/src/pose_json.cpp
  cpp/src/profile.cpp
  cpp/src/profile_kernel.cpp
  cpp/src/joint_path.cpp
  cpp/src/joint_path_build.cpp
  cpp/src/joint_path_fill.cpp
  cpp/src/ik.cpp
  cpp/src/ik_branch.cpp
  cpp/src/jerk_kinematics.cpp
  cpp/src/redundant_path.cpp
  cpp/src/flow_kinematics.cpp
  cpp/src/kernel_tables.cpp
  cpp/src/problem.cpp
  cpp/src/evaluate.cpp
  cpp/src/cruise_table.cpp
  cpp/src/direct_sweep.cpp
  cpp/src/peaks.cpp
  cpp/src/sweep_kernel.cpp
  cpp/src/box.cpp
  cpp/src/pso.cpp
  cpp/src/plan.cpp
  cpp/src/feasible_limits.cpp
  cpp/src/timing.cpp
  cpp/src/topp.cpp
  cpp/src/bound.cpp
  cpp/src/bound_certified.cpp
)
add_library(tetraj::core ALIAS tetraj_core)
target_include_directories(tetraj_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>)
target_link_libraries(tetraj_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE tetraj::kdl urdfdom::urdfdom_model)
target_compile_definitions(tetraj_core PUBLIC TETRAJ_VERSION="${TETRAJ_VERSION}")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tetraj_core PRIVATE -Wall -Wextra -Wpedantic)
endif()

# ---- Python extension ----
if(TETRAJ_BUILD_PYTHON)
  find_package(Python 3.8 COMPONENTS Interpreter Development.Module REQUIRED)
  if(NOT pybind11_DIR)
    execute_process(COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
                    OUTPUT_VARIABLE _pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(_pybind11_dir)
      set(pybind11_DIR "${_pybind11_dir}")
    endif()
  endif()
  find_package(pybind11 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "pybind11 not found: pip install pybind11 (or build with 'pip install .')")
  endif()
  pybind11_add_module(_core
    cpp/bindings/module.cpp
    cpp/bindings/bind_robot.cpp
    cpp/bindings/bind_urdf.cpp
    cpp/bindings/bind_path.cpp
    cpp/bindings/bind_problem.cpp
    cpp/bindings/bind_pso.cpp
    cpp/bindings/bind_timing.cpp
    cpp/bindings/bind_topp.cpp
    cpp/bindings/bind_bound.cpp
    cpp/bindings/bind_arrays.cpp
  )
  target_link_libraries(_core PRIVATE tetraj::core)
  if(TETRAJ_PYTHON_INPLACE)
    set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/python/tetraj")
  endif()
  install(TARGETS _core LIBRARY DESTINATION tetraj)
endif()

# ---- C++ tests ----
if(TETRAJ_BUILD_TESTS)
  find_package(GTest CONFIG QUIET)
  if(NOT TARGET GTest::gtest_main)
    find_package(GTest QUIET)
  endif()
  if(NOT TARGET GTest::gtest_main)
    message(FATAL_ERROR "GoogleTest not found. On Debian/Ubuntu: sudo apt-get install libgtest-dev "
                        "(or configure with -DTETRAJ_BUILD_TESTS=OFF)")
  endif()
  enable_testing()
  add_executable(tetraj_tests
    tests/cpp/test_robot.cpp
    tests/cpp/test_urdf.cpp
    tests/cpp/test_path.cpp
    tests/cpp/test_profile.cpp
    tests/cpp/test_problem.cpp
    tests/cpp/test_pso.cpp
    tests/cpp/test_timing.cpp
    tests/cpp/test_jerk.cpp
    tests/cpp/test_topp.cpp
    tests/cpp/test_cruise.cpp
    tests/cpp/test_grid_fill.cpp
    tests/cpp/test_grid.cpp
    tests/cpp/test_limits.cpp
    tests/cpp/test_cells.cpp
    tests/cpp/test_ik.cpp
  )
  # test_alloc interposes malloc, which the address sanitizer owns: it runs in plain builds only.
  if(NOT TETRAJ_SANITIZE)
    target_sources(tetraj_tests PRIVATE tests/cpp/test_alloc.cpp)
  endif()
  target_link_libraries(tetraj_tests PRIVATE tetraj::core GTest::gtest_main)
  target_compile_definitions(tetraj_tests PRIVATE TETRAJ_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  include(GoogleTest)
  gtest_discover_tests(tetraj_tests DISCOVERY_TIMEOUT 60)

  # The examples run as smoke tests.
  add_executable(tetraj_example_paper examples/paper_evaluate.cpp)
  target_link_libraries(tetraj_example_paper PRIVATE tetraj::core)
  add_test(NAME example_paper_evaluate COMMAND tetraj_example_paper --optimize)
endif()

# ---- benchmark ----
# Builds without Python: cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build --target tetraj_bench
if(TETRAJ_BUILD_BENCH)
  add_executable(tetraj_bench bench/tetraj_bench.cpp)
  target_link_libraries(tetraj_bench PRIVATE tetraj::core)
  if(TETRAJ_BUILD_TESTS)
    # A tiny setting, so that the benchmark cannot rot; its figures are not checked.
    add_test(NAME bench_quick
             COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:tetraj_bench>
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_quick.json -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/cmake/bench_quick.cmake)
  endif()
endif()
