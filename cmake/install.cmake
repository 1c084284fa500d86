# Installs the karc command, libkarc.a (and libkarc_kkt.a), the public headers (include/karc/karc.hpp and the
# headers it includes; no OMPL, IPOPT or yaml-cpp header among them) and a package config:
#   find_package(karc REQUIRED)  +  target_link_libraries(app PRIVATE karc::karc)
# See docs/library.md.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(KARC_PUBLIC_HEADERS
    check/checker.hpp check/footprint_check.hpp check/motion.hpp core/guide_path.hpp core/instance.hpp
    core/keep_out.hpp core/plan.hpp core/query.hpp core/trajectory.hpp geometry/environment.hpp
    geometry/footprint.hpp io/error.hpp io/instance.hpp
    io/solution.hpp model/model.hpp planner/free_flow.hpp planner/improve/improve.hpp planner/planner.hpp
    scenario/scenarios.hpp util/deadline.hpp util/log.hpp util/text.hpp)
foreach(header ${KARC_PUBLIC_HEADERS})
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES ${CMAKE_SOURCE_DIR}/src/karc/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/karc/${dir})
endforeach()
install(FILES ${CMAKE_SOURCE_DIR}/include/karc/karc.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/karc)

set_target_properties(karclib PROPERTIES EXPORT_NAME karc)
set(KARC_INSTALL_TARGETS karclib)
if(KARC_KKT_SOLVER)
  list(APPEND KARC_INSTALL_TARGETS karc_kkt)
endif()
install(TARGETS ${KARC_INSTALL_TARGETS} EXPORT karcTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS karc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(KARC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/karc)
install(EXPORT karcTargets NAMESPACE karc:: DESTINATION ${KARC_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/karcConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/karcConfig.cmake INSTALL_DESTINATION ${KARC_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/karcConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/karcConfig.cmake ${CMAKE_BINARY_DIR}/karcConfigVersion.cmake
        DESTINATION ${KARC_CMAKE_DIR})
