# KktSolver behind IPOPT's MA57 seam (docs/optimizer.md), its own target so that karc builds
# without it: -DKARC_KKT_SOLVER=OFF leaves IPOPT's MUMPS interface (whole solves serialised).
add_library(karc_kkt STATIC kkt_solver.cpp ma57_seam.cpp)
target_include_directories(karc_kkt PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
set_target_properties(karc_kkt PROPERTIES POSITION_INDEPENDENT_CODE ON) # as karclib (../../../../../CMakeLists.txt)
target_compile_options(karc_kkt PRIVATE -Wall -Wextra -fno-semantic-interposition)
target_link_libraries(karc_kkt PUBLIC PkgConfig::IPOPT Threads::Threads)
