# Benchmarks: built with the tests, run by hand or by tests/bench/*.sh; never asserted in ctest.
file(GLOB _bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${_bench_srcs})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  if(_name MATCHES "^bench_textures")
    # Texture benchmarks need only their library (no node, no gRPC build).
    # It writes its test images with OpenImageIO itself.
    target_link_libraries(${_name} PRIVATE tessera_textures OpenImageIO::OpenImageIO
                          benchmark::benchmark)
  elseif(_name MATCHES "^farm_sim")
    # The farm simulation drives the scheduler alone (no node, no gRPC build).
    target_link_libraries(${_name} PRIVATE tessera_scheduler)
  elseif(_name MATCHES "^bench_radiosity")
    # Radiosity benchmarks need only their library and the OBJ reader for the Cornell box.
    target_link_libraries(${_name} PRIVATE tessera_radiosity tinyobjloader::tinyobjloader
                          benchmark::benchmark)
  else()
    target_link_libraries(${_name} PRIVATE tessera_node benchmark::benchmark)
  endif()
  target_compile_definitions(${_name} PRIVATE TESSERA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
