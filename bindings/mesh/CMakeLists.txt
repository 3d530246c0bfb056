# The OpenMesh exporter (C++ over the C ABI): built when OpenMesh is found
# (Debian: libopenmesh-dev), skipped with a message otherwise.
find_package(OpenMesh CONFIG QUIET)
if(NOT OpenMesh_FOUND)
  message(STATUS "kerf: OpenMesh not found (apt-get install libopenmesh-dev): the mesh exporter is skipped")
  set(KERF_HAVE_OPENMESH OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "kerf: OpenMesh found: building the mesh exporter")
add_library(kerf_mesh_export STATIC kerf_mesh_export.cpp)
kerf_target_defaults(kerf_mesh_export)
set_target_properties(kerf_mesh_export PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(kerf_mesh_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# GCC 12 reports a false maybe-uninitialized inside OpenMesh's property
# templates (instantiated here, so not silenced as a system header)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(kerf_mesh_export PUBLIC -Wno-maybe-uninitialized)
endif()
target_link_libraries(kerf_mesh_export PUBLIC kerf::kerf_static OpenMeshCore)
set(KERF_HAVE_OPENMESH ON PARENT_SCOPE)
