# One GoogleTest executable per folder: tests/<area>/*.cpp -> test_<area>, linked against the
# area's own library so that each part can be built and tested on its own.
include(GoogleTest)
set(_link_image_io tessera_image_io)
set(_link_textures tessera_textures)
set(_link_radiosity tessera_radiosity OpenEXR::OpenEXR)  # OpenEXR: the Cycles reference image
set(_link_scheduler tessera_scheduler)
set(_link_renderer tessera_renderer)
# Tests that write their own test images use OpenImageIO directly; the renderer's libraries do
# not link it (it is a module loaded on first use).
set(_extra_textures OpenImageIO::OpenImageIO)
set(_extra_surface OpenImageIO::OpenImageIO)
# Everything else (farm, cli, extremes, ...) links the whole node and may run the binary.
file(GLOB _areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_area ${_areas})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_area} AND NOT _area STREQUAL "bench"
     AND NOT _area STREQUAL "data" AND NOT _area STREQUAL "fuzz")
    file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_area}/*.cpp)
    if(_srcs)
      add_executable(test_${_area} ${_srcs})
      target_compile_definitions(test_${_area} PRIVATE TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      if(DEFINED _link_${_area})
        target_link_libraries(test_${_area} PRIVATE ${_link_${_area}})
      else()
        target_link_libraries(test_${_area} PRIVATE tessera_node)
        target_compile_definitions(test_${_area} PRIVATE TESSERA_BINARY="$<TARGET_FILE:tessera>")
        add_dependencies(test_${_area} tessera)
      endif()
      target_link_libraries(test_${_area} PRIVATE ${_extra_${_area}} GTest::gtest GTest::gtest_main
                            GTest::gmock)
      gtest_discover_tests(test_${_area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${_area})
    endif()
  endif()
endforeach()
add_subdirectory(bench)
add_subdirectory(fuzz)  # corpus replays in every build; libFuzzer binaries with TESSERA_FUZZ
add_subdirectory(monitor)  # the web monitor in headless Chromium (Python, Selenium)
add_subdirectory(linking)  # no OpenImageIO at start-up (CMake script, no .cpp)
add_subdirectory(deploy)  # Python checks of deploy/ (no .cpp: not an area above)
add_subdirectory(python)  # pytest of the Python client against a real master (no .cpp either)
