# The layering of common/ (docs/architecture.md), lowest first; folders in one quoted group are
# one level and may not include each other. A file may include headers of its own folder and of
# lower levels only. Run as a script at every build (target lwir_layer_check):
#   cmake -DSOURCE_DIR=<repository> -P cmake/CheckLayers.cmake
cmake_policy(SET CMP0057 NEW)  # if(... IN_LIST ...)
# Level of each folder.
set(level 0)
foreach(line core logging config io fft ura optics "recon bolometer" "analysis kaist report" schemas pipeline
             cli stages)
  string(REPLACE " " ";" folders "${line}")
  foreach(folder IN LISTS folders)
    set(level_of_${folder} ${level})
  endforeach()
  math(EXPR level "${level} + 1")
endforeach()

file(GLOB_RECURSE files RELATIVE "${SOURCE_DIR}/common" "${SOURCE_DIR}/common/*.h"
     "${SOURCE_DIR}/common/*.cpp")
set(violations 0)
foreach(file IN LISTS files)
  string(REGEX MATCH "^[a-z_]+" own "${file}")
  if(NOT DEFINED level_of_${own})
    message(SEND_ERROR "common/${file}: folder '${own}' has no level in cmake/CheckLayers.cmake")
    math(EXPR violations "${violations} + 1")
    continue()
  endif()
  file(STRINGS "${SOURCE_DIR}/common/${file}" includes REGEX "^#include \"common/[a-z_]+/")
  foreach(include IN LISTS includes)
    string(REGEX REPLACE "^#include \"common/([a-z_]+)/.*" "\\1" other "${include}")
    if(other STREQUAL own)
      continue()
    endif()
    if(NOT DEFINED level_of_${other} OR NOT level_of_${other} LESS level_of_${own})
      message(SEND_ERROR "common/${file}: ${include} runs upward or sideways: ${other} is not "
                         "below ${own} (cmake/CheckLayers.cmake, docs/architecture.md)")
      math(EXPR violations "${violations} + 1")
    endif()
  endforeach()
endforeach()
# Inside common/stages/, no stage includes another stage's module (a stage is a folder of
# stages/ with a main; its module common/stages/<name with _>.h): what two stages share lives in
# a helper module there (camera_mtf, mtf_results, decoder_factory, reconstruct_frames, ...) or in
# a schema below (common/schemas/, docs/architecture.md).
file(GLOB stage_dirs RELATIVE "${SOURCE_DIR}/stages" "${SOURCE_DIR}/stages/*")
set(stage_modules "")
foreach(dir IN LISTS stage_dirs)
  if(EXISTS "${SOURCE_DIR}/stages/${dir}/main.cpp")
    string(REPLACE "-" "_" module "${dir}")
    list(APPEND stage_modules "${module}")
  endif()
endforeach()
file(GLOB stage_files RELATIVE "${SOURCE_DIR}/common/stages" "${SOURCE_DIR}/common/stages/*.h"
     "${SOURCE_DIR}/common/stages/*.cpp")
foreach(file IN LISTS stage_files)
  string(REGEX REPLACE "\\.(h|cpp)$" "" own "${file}")
  file(STRINGS "${SOURCE_DIR}/common/stages/${file}" includes
       REGEX "^#include \"common/stages/[a-z_]+\\.h\"")
  foreach(include IN LISTS includes)
    string(REGEX REPLACE "^#include \"common/stages/([a-z_]+)\\.h\".*" "\\1" other "${include}")
    if(NOT other STREQUAL own AND other IN_LIST stage_modules)
      message(SEND_ERROR "common/stages/${file}: ${include} is another stage's module; put what "
                         "they share in a helper module or a schema (docs/architecture.md)")
      math(EXPR violations "${violations} + 1")
    endif()
  endforeach()
endforeach()
if(violations GREATER 0)
  message(FATAL_ERROR "${violations} include(s) against the layering of common/")
endif()
