# Benchmarks: programs that print figures; they are not tests.
add_executable(kerf_bench_eval bench_eval.c)
kerf_target_defaults(kerf_bench_eval)
set_target_properties(kerf_bench_eval PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(kerf_bench_eval PRIVATE kerf::kerf_static)

add_executable(kerf_bench_surface bench_surface.c)
kerf_target_defaults(kerf_bench_surface)
set_target_properties(kerf_bench_surface PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(kerf_bench_surface PRIVATE kerf::kerf_static)

if(TARGET kerf_plot_core)
  add_executable(kerf_bench_plot bench_plot.c)
  kerf_target_defaults(kerf_bench_plot)
  set_target_properties(kerf_bench_plot PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
  target_link_libraries(kerf_bench_plot PRIVATE kerf_plot_core)
endif()

add_executable(kerf_bench_offset bench_offset.c)
kerf_target_defaults(kerf_bench_offset)
set_target_properties(kerf_bench_offset PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(kerf_bench_offset PRIVATE kerf::kerf_static)

add_executable(kerf_bench_trim bench_trim.c)
kerf_target_defaults(kerf_bench_trim)
set_target_properties(kerf_bench_trim PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_link_libraries(kerf_bench_trim PRIVATE kerf::kerf_static)
