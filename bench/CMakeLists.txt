# Benchmarks: `make -f Makefile.pipeline bench` builds and runs them. Each prints its own timing
# against a baseline measured in the same run; none is a test.
add_executable(lwir-bench-fzp-mask bench_fzp_mask.cpp)
target_link_libraries(lwir-bench-fzp-mask PRIVATE lwir_common)
set_target_properties(lwir-bench-fzp-mask PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_executable(lwir-bench-kirchhoff-sim bench_kirchhoff_sim.cpp)
target_link_libraries(lwir-bench-kirchhoff-sim PRIVATE lwir_common)
set_target_properties(lwir-bench-kirchhoff-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
# Not a benchmark by itself (no lwir-bench- prefix for `make bench`): a helper of the study.
add_executable(lwir-f-compare f_compare.cpp)
target_link_libraries(lwir-f-compare PRIVATE lwir_common)
set_target_properties(lwir-f-compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench/tools)
add_executable(lwir-bench-tikhonov bench_tikhonov.cpp)
target_link_libraries(lwir-bench-tikhonov PRIVATE lwir_common PkgConfig::LAPACKE)
set_target_properties(lwir-bench-tikhonov PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_executable(lwir-bench-bfgs-fit bench_bfgs_fit.cpp)
target_link_libraries(lwir-bench-bfgs-fit PRIVATE lwir_common)
set_target_properties(lwir-bench-bfgs-fit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
