# One executable per stage, lwir-<name>, all into build/bin so that Makefile.pipeline finds them.
set(LWIR_STAGES ura fzp-mask kirchhoff-sim tikhonov bfgs-fit sensor-sim reconstruct kaist-sample kaist-synth kaist-eval misalignment calibrate mtf lens-mtf mtf-compare design-study report)
foreach(stage IN LISTS LWIR_STAGES)
  add_executable(lwir-${stage} ${stage}/main.cpp)
  target_link_libraries(lwir-${stage} PRIVATE lwir_common)
  lwir_use_precompiled_headers(lwir-${stage})
  set_target_properties(lwir-${stage} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
set(LWIR_STAGES ${LWIR_STAGES} PARENT_SCOPE)
# What `make -f Makefile.pipeline` builds: the stages alone (not the tests or the benchmarks).
list(TRANSFORM LWIR_STAGES PREPEND lwir- OUTPUT_VARIABLE lwir_stage_targets)
add_custom_target(lwir_stage_executables)
add_dependencies(lwir_stage_executables ${lwir_stage_targets})

# `cmake --install build --prefix P`: the stage executables into P/bin, and into
# P/share/lensless-lwir the pipeline (Makefile.pipeline, pipelines/, configs/), its DAG rules and
# installed.mk, which points the pipeline at P/bin (docs/cluster.md).
include(GNUInstallDirs)
set(LWIR_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/lensless-lwir)
file(RELATIVE_PATH LWIR_BIN_FROM_SHARE /prefix/${LWIR_SHARE_DIR} /prefix/${CMAKE_INSTALL_BINDIR})
string(REPLACE ";" " " LWIR_STAGES_TEXT "${LWIR_STAGES}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/installed.mk.in ${CMAKE_BINARY_DIR}/installed.mk @ONLY)
install(TARGETS ${lwir_stage_targets} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The stages read their code version beside themselves (common/core/code_version.cpp): without
# it an installed stage's provenance would say "+unknown".
install(FILES ${CMAKE_BINARY_DIR}/bin/code_version.txt DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/Makefile.pipeline ${CMAKE_BINARY_DIR}/installed.mk
        DESTINATION ${LWIR_SHARE_DIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/pipelines ${PROJECT_SOURCE_DIR}/configs
        DESTINATION ${LWIR_SHARE_DIR} USE_SOURCE_PERMISSIONS)
install(CODE "
  set(dag \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${LWIR_SHARE_DIR}/pipeline_dag.mk\")
  execute_process(COMMAND \"$<TARGET_FILE:lwir-ura>\" --print-dag OUTPUT_FILE \"\${dag}\"
                  RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR \"lwir-ura --print-dag failed (\${status}): \${dag} not written\")
  endif()
  message(STATUS \"Installing: \${dag}\")")
