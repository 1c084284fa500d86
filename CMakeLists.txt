cmake_minimum_required(VERSION 3.22)
project(karc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(KARC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(KARC_BUILD_BENCH "Build the Google Benchmark target" ON)
option(KARC_KKT_SOLVER "Factorise IPOPT's KKT systems with karc's KktSolver (OFF: IPOPT's MUMPS)" ON)
option(KARC_PYTHON "Build the Python module karc when pybind11 and numpy are installed (docs/python.md)" ON)
option(KARC_FUZZ "Build only the libFuzzer targets of fuzz/ (clang; docs/hardening.md)" OFF)
set(KARC_SANITIZE "" CACHE STRING "Build with sanitizers: address (ASan+UBSan) or thread (TSan); docs/hardening.md")

if(KARC_FUZZ)
  find_package(Eigen3 REQUIRED NO_MODULE)
  find_package(yaml-cpp REQUIRED)
  add_subdirectory(fuzz)
  return()
endif()
if(KARC_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting malloc's alignment under ASan, while Debian's OMPL was built
  # trusting it: memory one side allocates the other would free the wrong way.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
elseif(KARC_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT KARC_SANITIZE STREQUAL "")
  message(FATAL_ERROR "KARC_SANITIZE must be empty, address or thread, not '${KARC_SANITIZE}'")
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ompl REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(SQLite3 REQUIRED)

# The library: every source under src/karc, one folder per concept, and the viewer's assets
# (src/karc/render/assets) embedded as a generated source (render/assets.hpp).
file(GLOB_RECURSE KARC_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/karc/*.cpp)
list(FILTER KARC_SOURCES EXCLUDE REGEX "/engine/optimize/kkt/")
set(KARC_ASSET_DIR ${CMAKE_SOURCE_DIR}/src/karc/render/assets)
file(GLOB KARC_ASSETS CONFIGURE_DEPENDS ${KARC_ASSET_DIR}/*)
set(KARC_ASSETS_CPP ${CMAKE_BINARY_DIR}/generated/karc_assets.cpp)
add_custom_command(
  OUTPUT ${KARC_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -DASSET_DIR=${KARC_ASSET_DIR} -DOUTPUT=${KARC_ASSETS_CPP} -P
          ${CMAKE_SOURCE_DIR}/cmake/EmbedAssets.cmake
  DEPENDS ${KARC_ASSETS} ${CMAKE_SOURCE_DIR}/cmake/EmbedAssets.cmake
  COMMENT "Embedding src/karc/render/assets"
  VERBATIM)
add_library(karclib STATIC ${KARC_SOURCES} ${KARC_ASSETS_CPP})
set_target_properties(karclib PROPERTIES OUTPUT_NAME karc)
target_include_directories(karclib PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/src>
                           $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(karclib SYSTEM PUBLIC "$<BUILD_INTERFACE:${OMPL_INCLUDE_DIRS}>")
# Position-independent, so that libkarc.a also links into shared objects (a user's plugin,
# the Python module); -fno-semantic-interposition keeps the inlining of a non-PIC build.
set_target_properties(karclib PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(karclib PRIVATE -Wall -Wextra -fno-semantic-interposition)
target_link_libraries(karclib PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
                      ${OMPL_LIBRARIES} PkgConfig::IPOPT Threads::Threads SQLite::SQLite3)
if(KARC_KKT_SOLVER)
  add_subdirectory(src/karc/engine/optimize/kkt)
  target_link_libraries(karclib PRIVATE karc_kkt)
  target_compile_definitions(karclib PRIVATE KARC_KKT_SOLVER)
endif()
# The git revision `karc bench` records, regenerated at every build (cmake/version.cmake).
set(KARC_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/karc/git_revision.hpp)
add_custom_target(karc_git_revision BYPRODUCTS ${KARC_VERSION_HEADER}
                  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${KARC_VERSION_HEADER}
                          -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake)
add_dependencies(karclib karc_git_revision)
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/karc/bench/machine.cpp PROPERTIES
                            INCLUDE_DIRECTORIES ${CMAKE_BINARY_DIR}/generated)

file(GLOB KARC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/karc/*.cpp)
add_executable(karc ${KARC_APP_SOURCES})
target_link_libraries(karc PRIVATE karclib CLI11::CLI11)
target_compile_options(karc PRIVATE -Wall -Wextra)

if(KARC_BUILD_TESTS)
  enable_testing()
endif()
# The Python module (python/CMakeLists.txt skips it, saying so, when pybind11 or numpy is missing).
if(KARC_PYTHON)
  add_subdirectory(python)
endif()

if(KARC_BUILD_TESTS)
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE KARC_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  if(NOT KARC_KKT_SOLVER)
    list(FILTER KARC_TESTS EXCLUDE REGEX "/engine/optimize/kkt/")
  endif()
  add_executable(karc_tests ${KARC_TESTS})
  target_link_libraries(karc_tests PRIVATE karclib GTest::gtest GTest::gtest_main)
  target_include_directories(karc_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests) # shared test helpers, e.g. planner/plan_helpers.hpp
  target_compile_definitions(karc_tests PRIVATE KARC_BINARY="$<TARGET_FILE:karc>"
                             KARC_DATA_DIR="${CMAKE_SOURCE_DIR}/data" KARC_TESTS_DIR="${CMAKE_SOURCE_DIR}/tests")
  add_dependencies(karc_tests karc)
  # ctest labels (ctest -L LABEL), one per test, by test suite: unit (in-process, seconds in
  # all), cli (runs the karc executable), planner (plans real multi-robot problems) and browser
  # (the viewer in headless Chromium) -- the slow ones. A suite not listed here is unit.
  set(KARC_SUITES_planner Karc GiveWay PrioritizedOpt DecoupledRrt CompositeRrt NaiveRrt Kcbs KcbsRrt Cbmpc DynobenchModels
      PlannerProgress Improve FreeFlow)
  set(KARC_SUITES_cli CliCheck CliScenarioRender TinySweep SweepLimits SweepCli)
  set(KARC_SUITES_browser Browser Report)
  include(GoogleTest)
  set(KARC_LABELLED "")
  foreach(label planner cli browser)
    list(TRANSFORM KARC_SUITES_${label} APPEND ".*" OUTPUT_VARIABLE suites)
    list(JOIN suites ":" filter)
    list(APPEND KARC_LABELLED ${suites})
    gtest_discover_tests(karc_tests TEST_FILTER "${filter}" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS
                         ${label})
  endforeach()
  list(JOIN KARC_LABELLED ":" labelled)
  gtest_discover_tests(karc_tests TEST_FILTER "-${labelled}" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS unit)
  # `karc bench` on a one-node Slurm cluster started by the script (skips without slurm/munge/root).
  add_test(NAME slurm_cluster COMMAND bash ${CMAKE_SOURCE_DIR}/tests/cluster/slurm_test.sh $<TARGET_FILE:karc>)
  set_tests_properties(slurm_cluster PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS cluster)
endif()

if(KARC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB_RECURSE KARC_BENCH CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
  if(KARC_BENCH)
    add_executable(karc_bench ${KARC_BENCH})
    target_link_libraries(karc_bench PRIVATE karclib benchmark::benchmark benchmark::benchmark_main)
    target_compile_definitions(karc_bench PRIVATE KARC_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
    target_include_directories(karc_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests) # tests/worlds.hpp
  endif()
endif()

# cmake --install: the library, its public headers and the package config (cmake/install.cmake).
include(cmake/install.cmake)
