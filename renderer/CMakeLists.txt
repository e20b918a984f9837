# renderer: knows nothing of gRPC or scheduling.
tessera_library(tessera_util util DEPS Imath::Imath fmt::fmt embree)
tessera_library(tessera_image_io image_io DEPS tessera_util tessera_proto OpenEXR::OpenEXR PNG::PNG
                spdlog::spdlog)
tessera_library(tessera_textures textures DEPS tessera_util TBB::tbb ${CMAKE_DL_LIBS})
# OpenImageIO lives in a module that tessera_textures dlopen()s when a scene first reads an image
# file: Debian's libOpenImageIO pulls in about 300 libraries (ffmpeg, OpenCV, GDAL, ...), whose
# loading and relocation cost every process 0.4 s before main(). Installed as
# <prefix>/lib/tessera/tessera_oiio.so next to <prefix>/bin/tessera; built into the same
# relative place, <build>/lib/tessera, which <build>/node/tessera and <build>/tests/test_* find
# as ../lib/tessera (image_library_module.cpp).
file(GLOB _oiio_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/textures/oiio/*.cpp)
add_library(tessera_oiio MODULE ${_oiio_srcs})
target_include_directories(tessera_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_oiio PRIVATE OpenImageIO::OpenImageIO fmt::fmt)
set_target_properties(tessera_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON
                      LIBRARY_OUTPUT_DIRECTORY ${TESSERA_MODULE_BUILD_DIR})
add_dependencies(tessera_textures tessera_oiio)  # whatever links the textures can load it
set_source_files_properties(
  textures/image_library_module.cpp PROPERTIES COMPILE_DEFINITIONS
  "TESSERA_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";TESSERA_BUILD_MODULE_DIR=\"${TESSERA_MODULE_BUILD_DIR}\"")
install(TARGETS tessera_oiio LIBRARY DESTINATION lib/tessera)
tessera_library(tessera_radiosity radiosity DEPS tessera_util embree TBB::tbb spdlog::spdlog)
# The zone weights' loop vectorises only when sqrt need not set errno (its argument is never
# negative there, and sqrtps rounds exactly as sqrtss: the same bits).
set_source_files_properties(light_zones.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
tessera_library(tessera_renderer . DEPS tessera_util tessera_image_io tessera_textures
                tessera_radiosity tessera_proto embree TBB::tbb tinyobjloader::tinyobjloader
                spdlog::spdlog)
