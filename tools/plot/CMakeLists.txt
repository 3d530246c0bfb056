# kerf-plot: the pen-plotter driver (docs/plotter.md).  The simulation
# backend always builds; the libgpiod backend when libgpiod is found.
find_package(PkgConfig QUIET)
set(KERF_PLOT_GPIOD OFF)
if(PkgConfig_FOUND)
  pkg_check_modules(GPIOD QUIET IMPORTED_TARGET libgpiod)
  if(GPIOD_FOUND)
    set(KERF_PLOT_GPIOD ON)
    # the API changed incompatibly in 2.0: one layer for each
    if(GPIOD_VERSION VERSION_LESS 2)
      set(KERF_PLOT_GPIO_API gpio_v1.c)
    else()
      set(KERF_PLOT_GPIO_API gpio_v2.c)
    endif()
  endif()
endif()
message(STATUS "kerf-plot: libgpiod backend ${KERF_PLOT_GPIOD} ${GPIOD_VERSION} ${KERF_PLOT_GPIO_API}")

# everything but the GPIO backend, which the tests link against a libgpiod test double
add_library(kerf_plot_core STATIC config.c paths.c planner.c stepper.c run.c backend_sim.c
            pen_pwm.c)
kerf_target_defaults(kerf_plot_core)
set_target_properties(kerf_plot_core PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(kerf_plot_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kerf_plot_core PUBLIC kerf::kerf_static m)

add_executable(kerf-plot main.c backend_gpiod.c ${KERF_PLOT_GPIO_API})
kerf_target_defaults(kerf-plot)
set_target_properties(kerf-plot PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(kerf-plot PRIVATE kerf_plot_core)
if(KERF_PLOT_GPIOD)
  target_compile_definitions(kerf-plot PRIVATE KERF_PLOT_HAVE_GPIOD=1)
  target_link_libraries(kerf-plot PRIVATE PkgConfig::GPIOD)
endif()
set(KERF_PLOT_GPIOD ${KERF_PLOT_GPIOD} PARENT_SCOPE)
set(KERF_PLOT_GPIO_API ${KERF_PLOT_GPIO_API} PARENT_SCOPE)
if(SKBUILD)
  install(TARGETS kerf-plot RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
else()
  install(TARGETS kerf-plot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
