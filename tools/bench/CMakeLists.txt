# Benchmarks: programs that print figures; they are not tests.
foreach(bench eval surface offset trim)
  add_executable(kerf_bench_${bench} bench_${bench}.c)
  kerf_target_defaults(kerf_bench_${bench})
  set_target_properties(kerf_bench_${bench} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
  target_link_libraries(kerf_bench_${bench} PRIVATE kerf::kerf_static)
endforeach()

if(TARGET kerf_plot_core)
  add_executable(kerf_bench_plot bench_plot.c)
  kerf_target_defaults(kerf_bench_plot)
  set_target_properties(kerf_bench_plot PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
  target_link_libraries(kerf_bench_plot PRIVATE kerf_plot_core)
endif()
