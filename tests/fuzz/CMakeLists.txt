# libFuzzer targets (scripts/fuzz builds and runs them): clang, with the
# library itself instrumented too (-fsanitize=fuzzer-no-link in the flags
# scripts/fuzz passes) and KERF_SANITIZE=address,undefined.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "KERF_BUILD_FUZZ needs clang (libFuzzer)")
endif()
# The kernel is numeric: its comparisons are of doubles and of small counts
# that the targets' inputs reach by construction (input.h), so tracing every
# integer comparison (trace-cmp, for finding magic values in parsers) buys it
# little and costs half of each run (measured: 50-60 % of the kernel
# targets' time).  The parsers of kerf-plot keep it.
target_compile_options(kerf_static PRIVATE -fno-sanitize-coverage=trace-cmp)
foreach(t bezier measure bspline intersect offset region patch surface solve)
  add_executable(fuzz_${t} fuzz_${t}.c)
  kerf_target_defaults(fuzz_${t})
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${t} PRIVATE kerf::kerf_static m)
endforeach()
if(KERF_BUILD_PLOT)
  add_executable(fuzz_plot fuzz_plot.c)
  kerf_target_defaults(fuzz_plot)
  target_compile_options(fuzz_plot PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_plot PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_plot PRIVATE kerf_plot_core)
endif()
