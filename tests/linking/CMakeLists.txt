# The programs and the libraries the test binaries link must not load OpenImageIO at start-up:
# it is a module (tessera_oiio.so) loaded when a scene first reads an image file. The check reads
# each ELF file's dynamic section; the module itself must list OpenImageIO, which shows the
# check would see it.
find_program(TESSERA_READELF readelf REQUIRED)
add_test(NAME Linking.NoOpenImageIOAtStartup
         COMMAND ${CMAKE_COMMAND} -DREADELF=${TESSERA_READELF}
                 "-DWITHOUT=$<TARGET_FILE:tessera>;$<TARGET_FILE:test_renderer>;$<TARGET_FILE:test_farm>"
                 -DWITH=$<TARGET_FILE:tessera_oiio> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_needed.cmake)
set_tests_properties(Linking.NoOpenImageIOAtStartup PROPERTIES LABELS "linking;textures")
