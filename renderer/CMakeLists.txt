# renderer: knows nothing of gRPC or scheduling.
tessera_library(tessera_util util DEPS Imath::Imath fmt::fmt embree)
tessera_library(tessera_image_io image_io DEPS tessera_util tessera_proto OpenEXR::OpenEXR PNG::PNG
                spdlog::spdlog)
tessera_library(tessera_textures textures DEPS tessera_util OpenImageIO::OpenImageIO TBB::tbb)
tessera_library(tessera_radiosity radiosity DEPS tessera_util embree TBB::tbb spdlog::spdlog)
tessera_library(tessera_renderer . DEPS tessera_util tessera_image_io tessera_textures
                tessera_radiosity tessera_proto embree TBB::tbb tinyobjloader::tinyobjloader
                spdlog::spdlog)
