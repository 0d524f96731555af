# The library, one static target per folder, each linked to the folders below it that it uses.
# The order (docs/architecture.md) is checked before anything compiles: an #include of a header
# from the same level or above fails the build (cmake/CheckLayers.cmake), and a call upward fails
# to link, since a lower library does not link the higher ones.
add_custom_target(lwir_layer_check ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake
  COMMENT "Checking that common/ includes only run downward")

# One precompiled header of the heavy library headers that most files include (parsing
# nlohmann/json and fmt alone costs about 1.8 s per file on this machine), built once and reused
# by every module, stage and test target (lwir_use_precompiled_headers). Eigen is left out: five
# files use it. LWIR_PRECOMPILED_HEADERS=OFF builds without it (each file then stands on its own
# includes, which that build checks).
option(LWIR_PRECOMPILED_HEADERS "Precompile the heavy library headers once" ON)
add_library(lwir_precompiled STATIC ${PROJECT_SOURCE_DIR}/cmake/precompiled.cpp)
target_link_libraries(lwir_precompiled PUBLIC fmt::fmt nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
if(LWIR_PRECOMPILED_HEADERS)
  target_precompile_headers(lwir_precompiled PRIVATE
    <nlohmann/json.hpp> <fmt/format.h> <fmt/ranges.h>
    <algorithm> <cmath> <complex> <cstdint> <filesystem> <fstream> <map> <optional> <string>
    <vector>)
endif()
function(lwir_use_precompiled_headers target)
  if(LWIR_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} REUSE_FROM lwir_precompiled)
  endif()
endfunction()

function(lwir_add_module name)
  cmake_parse_arguments(MODULE "" "" "SOURCES;LINKS" ${ARGN})
  add_library(lwir_${name} STATIC ${MODULE_SOURCES})
  target_include_directories(lwir_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(lwir_${name} ${MODULE_LINKS})
  add_dependencies(lwir_${name} lwir_layer_check)
  lwir_use_precompiled_headers(lwir_${name})
endfunction()


lwir_add_module(core
  SOURCES
    core/code_version.cpp
    core/hold_point.cpp
    core/sha256.cpp
  LINKS
    PUBLIC fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen Threads::Threads OpenMP::OpenMP_CXX
    PRIVATE OpenSSL::Crypto
)

lwir_add_module(logging
  SOURCES
    logging/log.cpp
    logging/progress.cpp
  LINKS
    PUBLIC lwir_core
)

lwir_add_module(config
  SOURCES
    config/config_node.cpp
    config/run_config.cpp
  LINKS
    PUBLIC lwir_core
)

lwir_add_module(io
  SOURCES
    io/artifact.cpp
    io/atomic_file.cpp
    io/curve_plot.cpp
    io/frame_source.cpp
    io/gdsii_writer.cpp
    io/hdf5_file.cpp
    io/image_io.cpp
    io/input_files.cpp
    io/library_versions.cpp
    io/run_directory.cpp
    io/staged_directory.cpp
  LINKS
    PUBLIC lwir_logging lwir_core ${HDF5_C_LIBRARIES}
    PRIVATE PkgConfig::OIIO PkgConfig::PLPLOT PkgConfig::FFTW3 OpenSSL::Crypto
)

lwir_add_module(fft
  SOURCES
    fft/fft.cpp
    fft/fft_wisdom.cpp
  LINKS
    PUBLIC lwir_io PkgConfig::FFTW3 ${FFTW3_THREADS_LIB} ${FFTW3F_THREADS_LIB}
)

lwir_add_module(ura
  SOURCES
    ura/circulant_operator.cpp
    ura/coded_aperture.cpp
    ura/difference_set.cpp
    ura/galois_field.cpp
    ura/number_theory.cpp
    ura/ura_artifact.cpp
    ura/ura_config.cpp
  LINKS
    PUBLIC lwir_fft lwir_config
)

lwir_add_module(optics
  SOURCES
    optics/as_built_record.cpp
    optics/camera_geometry.cpp
    optics/assembly.cpp
    optics/camera_simulation.cpp
    optics/column_cache.cpp
    optics/direction_selection.cpp
    optics/imaging_matrix.cpp
    optics/mask_artifact.cpp
    optics/mask_transmission.cpp
    optics/material.cpp
    optics/mask_design.cpp
    optics/mask_preview.cpp
    optics/mask_roll.cpp
    optics/fresnel_lens.cpp
    optics/kirchhoff_simulator.cpp
    optics/mask_spectrum.cpp
    optics/simulation_config.cpp
    optics/simulation_plan.cpp
    optics/radiometry.cpp
    optics/spectrum.cpp
    optics/zone_plate.cpp
    optics/zone_plate_layout.cpp
  LINKS
    PUBLIC lwir_ura
)

lwir_add_module(bolometer
  SOURCES
    bolometer/nuc.cpp
    bolometer/nuc_artifact.cpp
    bolometer/raw_frames.cpp
    bolometer/raw_simulation.cpp
  LINKS
    PUBLIC lwir_optics
)

lwir_add_module(recon
  SOURCES
    recon/cw_ssim.cpp
    recon/decoder_noise.cpp
    recon/fstar_artifact.cpp
    recon/ustar_artifact.cpp
    recon/image_quality.cpp
    recon/image_scores_io.cpp
    recon/measurement.cpp
    recon/quality_report.cpp
    recon/reconstruct_config.cpp
    recon/reconstructor.cpp
    recon/scenes.cpp
    recon/sensor_noise.cpp
    recon/temperature_scores.cpp
    recon/tikhonov.cpp
    recon/total_variation.cpp
    recon/ustar.cpp
    recon/ustar_scene_objective.cpp
  LINKS
    PUBLIC lwir_optics
    PRIVATE PkgConfig::LAPACKE
)

lwir_add_module(analysis
  SOURCES
    analysis/as_built_config.cpp
    analysis/assembly_fit.cpp
    analysis/calibration_config.cpp
    analysis/design_study.cpp
    analysis/misalignment_study.cpp
    analysis/mtf_comparison.cpp
    analysis/mtf_study.cpp
    analysis/psf_mtf.cpp
    analysis/slanted_edge_mtf.cpp
  LINKS
    PUBLIC lwir_recon
)

lwir_add_module(kaist
  SOURCES
    kaist/bbgt.cpp
    kaist/coco.cpp
    kaist/crop_annotations.cpp
    kaist/crop_images.cpp
    kaist/evaluation.cpp
    kaist/evaluation_config.cpp
    kaist/grey_kelvin.cpp
    kaist/kaist_layout.cpp
    kaist/sample_generator.cpp
    kaist/synth_config.cpp
    kaist/synth_crops.cpp
  LINKS
    PUBLIC lwir_recon
)

lwir_add_module(report
  SOURCES
    report/html_report.cpp
  LINKS
    PUBLIC lwir_io
)

lwir_add_module(schemas
  SOURCES
    schemas/calibration_artifact.cpp
    schemas/capture_manifest.cpp
    schemas/kaist_artifacts.cpp
    schemas/mtf_artifact.cpp
    schemas/reconstruct_artifact.cpp
    schemas/sensor_artifact.cpp
    schemas/table_artifacts.cpp
  LINKS
    PUBLIC lwir_analysis lwir_kaist lwir_bolometer
)

lwir_add_module(pipeline
  SOURCES
    pipeline/resource_estimate.cpp
    pipeline/stage_registry.cpp
  LINKS
    PUBLIC lwir_analysis lwir_kaist lwir_report lwir_bolometer
)

lwir_add_module(cli
  SOURCES
    cli/shard.cpp
    cli/stage_context.cpp
    cli/stage_main.cpp
  LINKS
    PUBLIC lwir_pipeline
)

lwir_add_module(stages
  SOURCES
    stages/bfgs_fit.cpp
    stages/calibrate.cpp
    stages/calibrate_captures.cpp
    stages/camera_mtf.cpp
    stages/decoder_factory.cpp
    stages/design_study.cpp
    stages/design_study_outcome.cpp
    stages/fzp_mask.cpp
    stages/kaist_eval.cpp
    stages/kaist_sample.cpp
    stages/kaist_synth.cpp
    stages/kirchhoff_sim.cpp
    stages/misalignment.cpp
    stages/lens_mtf.cpp
    stages/mtf.cpp
    stages/mtf_results.cpp
    stages/mtf_compare.cpp
    stages/reconstruct.cpp
    stages/reconstruct_frames.cpp
    stages/report.cpp
    stages/sensor_sim.cpp
    stages/tikhonov.cpp
    stages/ura.cpp
  LINKS
    PUBLIC lwir_cli lwir_schemas
    PRIVATE PkgConfig::GDSII
)

target_compile_definitions(lwir_core PRIVATE LWIR_PROJECT_VERSION="${PROJECT_VERSION}")
# Library headers are not ours to keep warning-free.
target_include_directories(lwir_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
# Complex products by the plain formula (no C99 inf/nan recovery calls): the simulator's inner
# loop vectorises (docs/simulation.md); the mask spectrum's build alike, so that its bits stay
# those of the file it was split from.
# That option changes a predefined macro, so the precompiled header cannot serve these files.
set_source_files_properties(optics/kirchhoff_simulator.cpp optics/mask_spectrum.cpp
                            PROPERTIES COMPILE_OPTIONS -fcx-limited-range
                            SKIP_PRECOMPILE_HEADERS ON)

# Everything, for the stage executables, the tests and the benchmarks.
add_library(lwir_common INTERFACE)
target_link_libraries(lwir_common INTERFACE lwir_stages)
