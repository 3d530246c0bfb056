# libkerf: the C99 kernel.  No dependencies beyond libm.
set(KERF_SOURCES
  src/status.c
  src/bernstein.c
  src/subdivide.c
  src/bspline.c
  src/curve.c
  src/area.c
  src/frame.c
  src/lsq.c
  src/newton.c
  src/roots.c
  src/offset_eval.c
  src/offset_error.c
  src/offset_cusps.c
  src/offset_fit.c
  src/offset_curve.c
  src/offset_check.c
  src/offset_methods.c
  src/offset_indirect.c
  src/regular.c
  src/spikes.c
  src/nesting.c
  src/boxtree.c
  src/rings.c
  src/intersect.c
  src/isect_closed.c
  src/trim/region.c
  src/trim/pieces.c
  src/trim/joins.c
  src/trim/evolute.c
  src/trim/raw.c
  src/trim/cut.c
  src/trim/classify.c
  src/trim/fillet.c
  src/trim/chain.c
  src/trim/untangle.c
  src/trim/cleanup.c
  src/trim/winding.c
  src/trim/crossing.c
  src/trim/union.c
  src/trim/offset.c
  src/surface/patch.c
  src/surface/bsurface.c
  src/surface/ridges.c
  src/surface/error.c
  src/surface/approx.c
  src/surface/mesh_cut.c
  src/surface/mesh.c
  src/surface/mesh_surface.c
  src/surface/mesh_zip.c
  src/surface/selfx.c)

configure_file(include/kerf/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/kerf/version.h @ONLY)

set(KERF_PUBLIC_HEADERS
  include/kerf/kerf.h
  include/kerf/common.h
  include/kerf/bezier.h
  include/kerf/bspline.h
  include/kerf/curve.h
  include/kerf/frame.h
  include/kerf/solve.h
  include/kerf/offset.h
  include/kerf/intersect.h
  include/kerf/trim.h
  include/kerf/surface.h
  ${CMAKE_CURRENT_BINARY_DIR}/include/kerf/version.h)

find_library(KERF_LIBM m)

function(kerf_library name type)
  add_library(${name} ${type} ${KERF_SOURCES})
  kerf_target_defaults(${name})
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                        OUTPUT_NAME kerf POSITION_INDEPENDENT_CODE ON)
  target_compile_definitions(${name} PRIVATE KERF_BUILDING)
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE src)
  if(KERF_LIBM)
    target_link_libraries(${name} PUBLIC ${KERF_LIBM})
  endif()
endfunction()

include(GNUInstallDirs)

kerf_library(kerf_static STATIC)
target_compile_definitions(kerf_static PUBLIC KERF_STATIC)
add_library(kerf::kerf_static ALIAS kerf_static)
set(KERF_INSTALL_TARGETS kerf_static)

if(KERF_BUILD_SHARED)
  kerf_library(kerf_shared SHARED)
  set_target_properties(kerf_shared PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${KERF_ABI_VERSION})
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE AND NOT WIN32)
    target_link_options(kerf_shared PRIVATE
      -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/kerf.map -Wl,--no-undefined)
    set_target_properties(kerf_shared PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kerf.map)
  endif()
  add_library(kerf::kerf ALIAS kerf_shared)
  list(APPEND KERF_INSTALL_TARGETS kerf_shared)
else()
  add_library(kerf::kerf ALIAS kerf_static)
endif()

# ---- install: headers, libraries, CMake package, pkg-config ----------------
include(CMakePackageConfigHelpers)
install(TARGETS ${KERF_INSTALL_TARGETS} EXPORT kerfTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${KERF_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kerf)
install(EXPORT kerfTargets NAMESPACE kerf:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kerf)
configure_package_config_file(kerfConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/kerfConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kerf)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/kerfConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kerfConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/kerfConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kerf)
file(RELATIVE_PATH KERF_PC_UP ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(kerf.pc.in ${CMAKE_CURRENT_BINARY_DIR}/kerf.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kerf.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
