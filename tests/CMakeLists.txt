# One GoogleTest executable per folder: tests/<area>/*.cpp -> test_<area>.
include(GoogleTest)
set(TESSERA_SOURCE_DIR ${PROJECT_SOURCE_DIR})
file(GLOB _areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_area ${_areas})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_area} AND NOT _area STREQUAL "bench"
     AND NOT _area STREQUAL "data")
    file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_area}/*.cpp)
    if(_srcs)
      add_executable(test_${_area} ${_srcs})
      target_link_libraries(test_${_area} PRIVATE tessera_node GTest::gtest GTest::gtest_main
                            GTest::gmock)
      target_compile_definitions(test_${_area} PRIVATE
        TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        TESSERA_BINARY="$<TARGET_FILE:tessera>")
      add_dependencies(test_${_area} tessera)
      gtest_discover_tests(test_${_area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${_area})
    endif()
  endif()
endforeach()
add_subdirectory(bench)
