find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Shared by both test executables: scratch directories, running commands, the tiny camera.
add_library(lwir_test_helpers STATIC unit/main.cpp unit/test_helpers.cpp)
target_include_directories(lwir_test_helpers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_link_libraries(lwir_test_helpers PUBLIC lwir_common Catch2::Catch2)
lwir_use_precompiled_headers(lwir_test_helpers)
target_compile_definitions(lwir_test_helpers PUBLIC
  LWIR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LWIR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

# In-process tests of the library, a module at a time; each TEST_CASE is its own ctest test. A
# test that prints LWIR_SKIP's marker could not run here: ctest reports it as skipped.
add_executable(lwir_unit_tests
  unit/test_analysis.cpp
  unit/test_artifact.cpp
  unit/test_artifact_schemas.cpp
  unit/test_circulant_operator.cpp
  unit/test_coded_aperture.cpp
  unit/test_config.cpp
  unit/test_cw_ssim.cpp
  unit/test_design_study.cpp
  unit/test_difference_set.cpp
  unit/test_fft.cpp
  unit/test_galois_field.cpp
  unit/test_gdsii.cpp
  unit/test_html_report.cpp
  unit/test_image_io.cpp
  unit/test_input_files.cpp
  unit/test_kaist.cpp
  unit/test_kaist_eval.cpp
  unit/test_kirchhoff_simulator.cpp
  unit/test_calibration.cpp
  unit/test_checkpoint.cpp
  unit/test_lens_camera.cpp
  unit/test_mask_design.cpp
  unit/test_mtf_study.cpp
  unit/test_number_theory.cpp
  unit/test_phase_elements.cpp
  unit/test_progress.cpp
  unit/test_quality_report.cpp
  unit/test_reconstruct.cpp
  unit/test_radiometry.cpp
  unit/test_spectrum.cpp
  unit/test_tikhonov.cpp
  unit/test_total_variation.cpp
  unit/test_ustar.cpp
  unit/test_zone_plate.cpp
)
target_link_libraries(lwir_unit_tests PRIVATE lwir_test_helpers PkgConfig::GDSII)
lwir_use_precompiled_headers(lwir_unit_tests)
# --warn NoTests: a test whose name ctest cannot pass back intact (a ';' splits it) matches
# nothing, and fails instead of passing without running.
catch_discover_tests(lwir_unit_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     EXTRA_ARGS --warn NoTests
                     PROPERTIES SKIP_REGULAR_EXPRESSION "LWIR-SKIPPED:")

# The stages as a user runs them: these tests spawn the stage executables.
add_executable(lwir_stage_tests
  stages/test_design_study_stage.cpp
  stages/test_kaist_eval_stage.cpp
  stages/test_kaist_synth_stage.cpp
  stages/test_kirchhoff_columns.cpp
  stages/test_kirchhoff_resume.cpp
  stages/test_kirchhoff_stage.cpp
  stages/test_misalignment_stage.cpp
  stages/test_calibrate_stage.cpp
  stages/test_lens_stage.cpp
  stages/test_reconstruct_stage.cpp
  stages/test_run_guarantees.cpp
  stages/test_stage_cli.cpp
)
target_link_libraries(lwir_stage_tests PRIVATE lwir_test_helpers)
lwir_use_precompiled_headers(lwir_stage_tests)
list(TRANSFORM LWIR_STAGES PREPEND lwir- OUTPUT_VARIABLE stage_targets)
add_dependencies(lwir_stage_tests ${stage_targets})
catch_discover_tests(lwir_stage_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     EXTRA_ARGS --warn NoTests
                     PROPERTIES SKIP_REGULAR_EXPRESSION "LWIR-SKIPPED:")

# Drives Makefile.pipeline on a copy of the demo config (no-op, key edits, malformed config).
add_test(NAME pipeline.dag
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/test_dag.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR})
set_tests_properties(pipeline.dag PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)

# The build's layer check refuses an upward, a sideways and a stage-to-stage include.
add_test(NAME pipeline.layer_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/test_layer_check.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(pipeline.layer_check PROPERTIES TIMEOUT 120)

# `cmake --install` into a scratch prefix and a run of the pipeline from it.
add_test(NAME pipeline.install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/test_install.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR})
set_tests_properties(pipeline.install PROPERTIES TIMEOUT 600)

# The cluster path on a real one-node Slurm started by the test (root; skipped without it).
add_executable(lwir-test-dataset-sha256 tools/dataset_sha256.cpp)
target_link_libraries(lwir-test-dataset-sha256 PRIVATE lwir_common)
set_target_properties(lwir-test-dataset-sha256 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_test(NAME cluster.slurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_slurm.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR})
set_tests_properties(cluster.slurm PROPERTIES TIMEOUT 900 SKIP_REGULAR_EXPRESSION "LWIR-SKIPPED:")
