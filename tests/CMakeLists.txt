# kerf tests: Catch2 (v2, Debian's catch2) per kernel module, a pure-C99 ABI
# test, and a header test compiling every public header as C99 -pedantic and
# as C++17 on its own.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(kerf_kernel_tests
  kernel/main.cpp
  kernel/test_bezier.cpp
  kernel/test_bspline.cpp
  kernel/test_curve.cpp
  kernel/test_frame.cpp
  kernel/test_solve.cpp
  kernel/test_badinput.cpp
  kernel/test_offset.cpp
  kernel/test_intersect.cpp
  kernel/test_trim.cpp
  kernel/test_surface.cpp
  kernel/test_threads.cpp)
kerf_target_defaults(kerf_kernel_tests)
set_target_properties(kerf_kernel_tests PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
find_package(Threads REQUIRED)
target_link_libraries(kerf_kernel_tests PRIVATE kerf::kerf Catch2::Catch2 Threads::Threads)
catch_discover_tests(kerf_kernel_tests TEST_PREFIX "kernel: ")

# The trimming's and the driver's thresholds at their boundaries (their
# constants pinned: tools/constants/pin.py), over the static library: some
# rules are tested on the internal step they steer.
add_executable(kerf_rule_tests kernel/main.cpp kernel/test_rules.cpp)
kerf_target_defaults(kerf_rule_tests)
set_target_properties(kerf_rule_tests PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(kerf_rule_tests PRIVATE ${PROJECT_SOURCE_DIR}/kernel/src)
target_link_libraries(kerf_rule_tests PRIVATE kerf::kerf_static Catch2::Catch2)
catch_discover_tests(kerf_rule_tests TEST_PREFIX "rules: ")

# Internal helpers (box tree, closed-form intersections) against brute
# force: C99 over the static library, which keeps the kerf__ symbols.
add_executable(kerf_internal_tests internal/test_internal.c)
kerf_target_defaults(kerf_internal_tests)
set_target_properties(kerf_internal_tests PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_include_directories(kerf_internal_tests PRIVATE ${PROJECT_SOURCE_DIR}/kernel/src)
target_link_libraries(kerf_internal_tests PRIVATE kerf::kerf_static)
add_test(NAME "internal: box tree and closed-form intersections against brute force" COMMAND kerf_internal_tests)

# Pure C99 program over the shared library: the ABI as a C user sees it.
add_executable(kerf_abi_test abi/abi_test.c)
kerf_target_defaults(kerf_abi_test)
set_target_properties(kerf_abi_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(kerf_abi_test PRIVATE kerf::kerf)
add_test(NAME "abi: pure C99 program" COMMAND kerf_abi_test)

# Header test: each public header alone, as strict C99 and as C++17.
set(KERF_HEADERS kerf common bezier bspline curve frame solve offset intersect trim version)
set(KERF_HEADERTEST_SOURCES)
foreach(h ${KERF_HEADERS})
  set(src_c ${CMAKE_CURRENT_BINARY_DIR}/headertest/${h}_c.c)
  set(src_cxx ${CMAKE_CURRENT_BINARY_DIR}/headertest/${h}_cxx.cpp)
  file(WRITE ${src_c} "#include <kerf/${h}.h>\n#include <kerf/${h}.h>\nint kerf_headertest_${h}_c(void);\nint kerf_headertest_${h}_c(void) { return 0; }\n")
  file(WRITE ${src_cxx} "#include <kerf/${h}.h>\nint kerf_headertest_${h}_cxx();\nint kerf_headertest_${h}_cxx() { return 0; }\n")
  list(APPEND KERF_HEADERTEST_SOURCES ${src_c} ${src_cxx})
endforeach()
add_library(kerf_headertest OBJECT ${KERF_HEADERTEST_SOURCES})
target_include_directories(kerf_headertest PRIVATE ${PROJECT_SOURCE_DIR}/kernel/include
                           ${PROJECT_BINARY_DIR}/kernel/include)
set_target_properties(kerf_headertest PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                      CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(kerf_headertest PRIVATE -Wall -Wextra -pedantic -Werror
                       $<$<COMPILE_LANGUAGE:C>:-pedantic-errors -Wstrict-prototypes>)
# Built as part of the test stage: a header that does not compile fails the test.
add_test(NAME "headers: C99 -pedantic and C++17"
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target kerf_headertest)

# Exported symbols: only kerf_ names in the shared library.
if(TARGET kerf_shared)
  add_test(NAME "abi: only kerf_ symbols exported"
           COMMAND ${CMAKE_COMMAND} -DLIB=$<TARGET_FILE:kerf_shared>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_exports.cmake)
endif()

# Install rules: a consumer builds against the installed tree through
# find_package(kerf) and through pkg-config.  (Not in sanitizer builds: the
# installed library would need the sanitizer runtime in the consumer.)
if(TARGET kerf_shared AND NOT KERF_SANITIZE)
  add_test(NAME "install: find_package and pkg-config consumers"
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/install
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install-check
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
endif()

# The OpenMesh exporter: meshes written in every format and read back by OpenMesh.
if(KERF_HAVE_OPENMESH)
  add_executable(kerf_mesh_tests mesh/test_mesh_export.cpp kernel/main.cpp)
  kerf_target_defaults(kerf_mesh_tests)
  set_target_properties(kerf_mesh_tests PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_link_libraries(kerf_mesh_tests PRIVATE kerf_mesh_export Catch2::Catch2)
  add_test(NAME mesh:export COMMAND kerf_mesh_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()

# kerf-plot: the planner and step generator, and the libgpiod backend against
# a test double of libgpiod compiled against the real <gpiod.h>.
if(TARGET kerf_plot_core)
  set(KERF_PLOT_TEST_SOURCES plot/main.cpp plot/test_planner.cpp plot/test_inputs.cpp)
  find_path(KERF_GPIOD_INCLUDE gpiod.h)
  if(KERF_GPIOD_INCLUDE AND KERF_PLOT_GPIOD AND KERF_PLOT_GPIO_API STREQUAL "gpio_v1.c")
    list(APPEND KERF_PLOT_TEST_SOURCES plot/test_gpiod_backend.cpp plot/gpiod_double.cpp
         ${PROJECT_SOURCE_DIR}/tools/plot/backend_gpiod.c ${PROJECT_SOURCE_DIR}/tools/plot/gpio_v1.c)
  endif()
  add_executable(kerf_plot_tests ${KERF_PLOT_TEST_SOURCES})
  kerf_target_defaults(kerf_plot_tests)
  set_target_properties(kerf_plot_tests PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                        C_STANDARD 99 C_STANDARD_REQUIRED ON)
  target_link_libraries(kerf_plot_tests PRIVATE kerf_plot_core Catch2::Catch2)
  if(KERF_GPIOD_INCLUDE AND KERF_PLOT_GPIOD AND KERF_PLOT_GPIO_API STREQUAL "gpio_v1.c")
    target_compile_definitions(kerf_plot_tests PRIVATE KERF_PLOT_HAVE_GPIOD=1)
    target_include_directories(kerf_plot_tests PRIVATE ${KERF_GPIOD_INCLUDE})
  endif()
  catch_discover_tests(kerf_plot_tests TEST_PREFIX "plot: ")
endif()

# The VM test (scripts/test-plotter-vm): a static program run under qemu
# against gpio-sim, built when libgpiod's static library is there; with
# KERF_GPIOD2_INCLUDE and KERF_GPIOD2_LIB (libgpiod 2's gpiod.h directory and
# static library, as the gpio-sim-qemu tool builds them from PyPI's gpiod
# sdist) also against libgpiod 2.
# Not a CTest test: it needs the VM.  No sanitizers in a static binary.
set(KERF_GPIOD2_INCLUDE "" CACHE PATH "libgpiod 2's include directory, for the v2 VM test")
set(KERF_GPIOD2_LIB "" CACHE FILEPATH "libgpiod 2's static library, for the v2 VM test")
function(kerf_plot_vmtest name api include lib)
  add_executable(${name} plot/vm_gpio_sim.c ${PROJECT_SOURCE_DIR}/tools/plot/backend_gpiod.c
                 ${PROJECT_SOURCE_DIR}/tools/plot/${api})
  kerf_target_defaults(${name})
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
  target_compile_definitions(${name} PRIVATE KERF_PLOT_HAVE_GPIOD=1)
  target_include_directories(${name} BEFORE PRIVATE ${include})
  target_link_libraries(${name} PRIVATE kerf_plot_core ${lib})
  target_link_options(${name} PRIVATE -static)
endfunction()
if(TARGET kerf_plot_core AND NOT KERF_SANITIZE)
  find_library(KERF_GPIOD_STATIC NAMES libgpiod.a)
  if(KERF_GPIOD_STATIC AND KERF_GPIOD_INCLUDE AND KERF_PLOT_GPIO_API STREQUAL "gpio_v1.c")
    kerf_plot_vmtest(kerf_plot_vmtest gpio_v1.c ${KERF_GPIOD_INCLUDE} ${KERF_GPIOD_STATIC})
  endif()
  if(KERF_GPIOD2_INCLUDE AND KERF_GPIOD2_LIB)
    kerf_plot_vmtest(kerf_plot_vmtest_v2 gpio_v2.c ${KERF_GPIOD2_INCLUDE} ${KERF_GPIOD2_LIB})
  endif()
endif()

# kerf-plot's command line end to end (under the sanitizers in that build):
# a simulated plot of the gallery's G-code with trace, plan and preview, a
# dry run, the configuration printout, and refusals with their messages.
if(TARGET kerf-plot)
  set(_kp $<TARGET_FILE:kerf-plot>)
  set(_plate ${PROJECT_SOURCE_DIR}/docs/gallery/plate.gcode)
  add_test(NAME "plot: cli simulated plot"
           COMMAND ${_kp} --backend sim --trace plot.trace --plan plot.plan --preview plot.svg
                   --set machine.origin_x=-60 --set machine.origin_y=-60 plot ${_plate})
  set_tests_properties("plot: cli simulated plot" PROPERTIES PASS_REGULAR_EXPRESSION "plotted 8 paths")
  add_test(NAME "plot: cli dry run of the example configuration"
           COMMAND ${_kp} -c ${PROJECT_SOURCE_DIR}/docs/plotter-example.cfg --backend sim --dry-run
                   --set machine.origin_x=-60 --set machine.origin_y=-60 plot ${_plate})
  set_tests_properties("plot: cli dry run of the example configuration" PROPERTIES
                       PASS_REGULAR_EXPRESSION "work area 280 x 200 mm: ok")
  # refusals: the exit status (2) and the message; a sanitizer report would
  # change the status
  function(kerf_plot_refusal name message)
    add_test(NAME "plot: cli refuses ${name}"
             COMMAND sh -c "\"$0\" \"$@\"; echo \"exit status [$?]\"" ${_kp} ${ARGN})
    set_tests_properties("plot: cli refuses ${name}" PROPERTIES
                         PASS_REGULAR_EXPRESSION "${message}.*exit status \\[2\\]")
  endfunction()
  kerf_plot_refusal("a drawing outside the work area" "outside the work area"
                    --backend sim --dry-run plot ${_plate})
  kerf_plot_refusal("an unknown key" "x.speed: unknown key" --set x.speed=3 config)
  kerf_plot_refusal("a broken JSON file" "not valid JSON"
                    --backend sim plot ${PROJECT_SOURCE_DIR}/tests/data/bad_truncated.json)
  kerf_plot_refusal("an SVG (kerf plot converts it)" "unknown file type"
                    --backend sim plot ${PROJECT_SOURCE_DIR}/docs/gallery/plate.svg)
  add_test(NAME "plot: cli prints the configuration"
           COMMAND ${_kp} -c ${PROJECT_SOURCE_DIR}/docs/plotter-example.cfg config)
  set_tests_properties("plot: cli prints the configuration" PROPERTIES
                       PASS_REGULAR_EXPRESSION "x_step = GPIO17")
endif()
