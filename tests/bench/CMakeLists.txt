# Benchmarks: built with the tests, run by hand or by tests/bench/*.sh; never asserted in ctest.
file(GLOB _bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${_bench_srcs})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE tessera_node benchmark::benchmark)
endforeach()
