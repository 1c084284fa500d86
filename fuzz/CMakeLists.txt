# libFuzzer targets for the readers and the checker (docs/hardening.md). Configured by the
# top-level CMakeLists.txt with -DKARC_FUZZ=ON and clang. Only the folders they need are
# built (base layer, files, checker, models, geometry, util: no OMPL, IPOPT or SQLite),
# with the fuzzer's coverage instrumentation, ASan and UBSan.
file(GLOB_RECURSE KARC_FUZZ_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/karc/*.cpp)
list(FILTER KARC_FUZZ_LIB_SOURCES INCLUDE REGEX "/src/karc/(check|core|geometry|io|model|util)/")
add_library(karc_fuzzlib STATIC ${KARC_FUZZ_LIB_SOURCES})
target_include_directories(karc_fuzzlib PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(karc_fuzzlib PUBLIC Eigen3::Eigen yaml-cpp)
# Debian's yaml-cpp is not instrumented; Eigen must free what it allocates the same way
# inside and outside the sanitized code (see KARC_SANITIZE).
target_compile_definitions(karc_fuzzlib PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
target_compile_options(karc_fuzzlib PUBLIC -g -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_link_options(karc_fuzzlib PUBLIC -fsanitize=address,undefined)
foreach(target instance solution checker)
  add_executable(fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE karc_fuzzlib)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
