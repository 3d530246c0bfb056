# The Python extension module _kerf (pybind11), linked statically against
# libkerf so the wheel carries no shared library of its own.
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_kerf src/module.cpp src/convert.cpp src/curves.cpp src/offsets.cpp src/regions.cpp
                    src/surfaces.cpp src/mesh.cpp src/solvers.cpp)
kerf_target_defaults(_kerf)
set_target_properties(_kerf PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_link_libraries(_kerf PRIVATE kerf::kerf_static)
if(KERF_HAVE_OPENMESH)
  # the mesh exporter (OpenMesh, a system library at run time)
  target_link_libraries(_kerf PRIVATE kerf_mesh_export)
  target_compile_definitions(_kerf PRIVATE KERF_HAVE_OPENMESH=1)
endif()
install(TARGETS _kerf LIBRARY DESTINATION kerf)
