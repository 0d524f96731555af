# One executable per stage, lwir-<name>, all into build/bin so that Makefile.pipeline finds them.
set(LWIR_STAGES ura fzp-mask kirchhoff-sim tikhonov bfgs-fit sensor-sim reconstruct kaist-sample kaist-synth kaist-eval misalignment mtf mtf-compare design-study report)
foreach(stage IN LISTS LWIR_STAGES)
  add_executable(lwir-${stage} ${stage}/main.cpp)
  target_link_libraries(lwir-${stage} PRIVATE lwir_common)
  set_target_properties(lwir-${stage} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
set(LWIR_STAGES ${LWIR_STAGES} PARENT_SCOPE)
