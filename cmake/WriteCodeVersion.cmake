# Script mode: writes OUTPUT with "<project version>+<git describe>" of SOURCE_DIR, if changed.
find_package(Git QUIET)
set(description "${PROJECT_VERSION}+nogit")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SOURCE_DIR} describe --always --dirty --tags
                  OUTPUT_VARIABLE git_description OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE git_result ERROR_QUIET)
  if(git_result EQUAL 0 AND git_description)
    set(description "${PROJECT_VERSION}+${git_description}")
  endif()
endif()
set(old_description "")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old_description)
  string(STRIP "${old_description}" old_description)
endif()
if(NOT old_description STREQUAL description)
  file(WRITE ${OUTPUT} "${description}\n")
endif()
