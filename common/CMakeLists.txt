# The science and shared machinery of every stage, as one library.
add_library(lwir_common
  cli/log.cpp
  cli/progress.cpp
  cli/stage_main.cpp
  config/config_node.cpp
  config/run_config.cpp
  core/code_version.cpp
  core/library_versions.cpp
  core/sha256.cpp
  fft/fft.cpp
  io/artifact.cpp
  io/atomic_file.cpp
  io/hdf5_file.cpp
  io/gdsii_writer.cpp
  io/image_io.cpp
  io/line_plot.cpp
  optics/camera_geometry.cpp
  optics/imaging_matrix.cpp
  optics/mask_artifact.cpp
  optics/mask_design.cpp
  optics/mask_preview.cpp
  optics/sensor_simulation.cpp
  optics/spectrum.cpp
  optics/zone_plate.cpp
  pipeline/stage_registry.cpp
  recon/test_scenes.cpp
  recon/tikhonov.cpp
  recon/ustar.cpp
  ura/circulant_operator.cpp
  ura/coded_aperture.cpp
  ura/difference_set.cpp
  ura/galois_field.cpp
  ura/number_theory.cpp
  ura/ura_artifact.cpp
  ura/ura_config.cpp
)
target_include_directories(lwir_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(lwir_common PRIVATE LWIR_PROJECT_VERSION="${PROJECT_VERSION}")
# Library headers are not ours to keep warning-free.
target_include_directories(lwir_common SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(lwir_common
  PUBLIC
    Eigen3::Eigen
    nlohmann_json::nlohmann_json
    fmt::fmt
    ${HDF5_C_LIBRARIES}
    Threads::Threads
    OpenMP::OpenMP_CXX
  PRIVATE
    PkgConfig::OIIO
    PkgConfig::FFTW3
    ${FFTW3_THREADS_LIB}
    ${FFTW3F_THREADS_LIB}
    OpenSSL::Crypto
    PkgConfig::LAPACKE
)
