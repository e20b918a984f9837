# cmake -DREADELF=readelf -DWITHOUT="a;b" -DWITH="c" -P check_needed.cmake
# Fails unless every file in WITHOUT has no libOpenImageIO in its DT_NEEDED entries and every
# file in WITH has one.
function(needed_libraries file out)
  execute_process(COMMAND ${READELF} -d ${file} RESULT_VARIABLE rc OUTPUT_VARIABLE text
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${READELF} -d ${file} failed (${rc}): ${err}")
  endif()
  string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*\\[[^]\n]+\\]" lines "${text}")
  if(NOT lines)
    message(FATAL_ERROR "${file}: no DT_NEEDED entries found in:\n${text}")
  endif()
  set(${out} "${lines}" PARENT_SCOPE)
endfunction()

foreach(file ${WITHOUT})
  needed_libraries(${file} lines)
  foreach(line ${lines})
    if(line MATCHES "libOpenImageIO")
      message(FATAL_ERROR "${file} needs OpenImageIO at start-up: ${line}")
    endif()
  endforeach()
  message(STATUS "${file}: no OpenImageIO among its DT_NEEDED entries")
endforeach()

foreach(file ${WITH})
  needed_libraries(${file} lines)
  if(NOT lines MATCHES "libOpenImageIO")
    message(FATAL_ERROR "${file} should need libOpenImageIO but lists only: ${lines}")
  endif()
  message(STATUS "${file}: needs OpenImageIO")
endforeach()
