# Fuzz targets. Every build replays the seed corpus and the inputs of fixed findings through
# each target as a test (fuzz_replay_*), with any compiler. With -DTESSERA_FUZZ=ON (clang), each
# target is also built as a libFuzzer binary (fuzz_*); tests/fuzz/run.sh builds those in their
# own directory, build-fuzz/, and runs them (see docs/RELIABILITY.md).
option(TESSERA_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
set(_fuzz_targets fuzz_scene_text fuzz_obj_mtl fuzz_exr_tile fuzz_farm_requests)
set(_fuzz_link_fuzz_scene_text tessera_renderer)
set(_fuzz_link_fuzz_obj_mtl tessera_renderer)
set(_fuzz_link_fuzz_exr_tile tessera_image_io)
set(_fuzz_link_fuzz_farm_requests tessera_node)

foreach(_target ${_fuzz_targets})
  add_executable(${_target}_replay ${_target}.cpp replay_main.cpp)
  target_link_libraries(${_target}_replay PRIVATE ${_fuzz_link_${_target}})
  add_test(NAME fuzz_replay_${_target}
           COMMAND ${_target}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_target}
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${_target})
  set_tests_properties(fuzz_replay_${_target} PROPERTIES LABELS fuzz TIMEOUT 300)
  if(TESSERA_FUZZ)
    add_executable(${_target} ${_target}.cpp)
    target_link_libraries(${_target} PRIVATE ${_fuzz_link_${_target}})
    target_link_options(${_target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
