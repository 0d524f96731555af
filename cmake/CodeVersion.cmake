# Writes build/bin/code_version.txt (`git describe` of the source tree) at every build, only when
# the description changed. The stages read it at start-up instead of compiling it in, so that a
# commit that changes no code does not relink the stages (a relinked stage makes its artifacts
# stale and reruns it).
set(LWIR_CODE_VERSION_FILE ${CMAKE_BINARY_DIR}/bin/code_version.txt)
set(LWIR_CODE_VERSION_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DOUTPUT=${LWIR_CODE_VERSION_FILE} -DPROJECT_VERSION=${PROJECT_VERSION}
    -P ${CMAKE_SOURCE_DIR}/cmake/WriteCodeVersion.cmake)
add_custom_target(lwir_code_version ALL COMMAND ${LWIR_CODE_VERSION_COMMAND}
                  BYPRODUCTS ${LWIR_CODE_VERSION_FILE})
execute_process(COMMAND ${LWIR_CODE_VERSION_COMMAND})
