# Generates code_version.cpp holding `git describe`, rewritten only when the description changes so
# that an unchanged tree does not relink the stages (a relinked stage makes its artifacts stale).
set(LWIR_CODE_VERSION_CPP ${CMAKE_BINARY_DIR}/generated/code_version.cpp)
add_custom_target(lwir_code_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${LWIR_CODE_VERSION_CPP}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/WriteCodeVersion.cmake
  BYPRODUCTS ${LWIR_CODE_VERSION_CPP}
  COMMENT "Checking code version")
# Also at configure time, so the file exists before the first build.
execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${LWIR_CODE_VERSION_CPP}
                -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/WriteCodeVersion.cmake)
