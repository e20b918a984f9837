cmake_minimum_required(VERSION 3.25)
project(tessera VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Warnings are errors-in-spirit: the tree stays clean at -Wall -Wextra.
add_compile_options(-Wall -Wextra)

find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(Imath REQUIRED)
find_package(Protobuf REQUIRED) # module mode: Debian's protobuf has no CMake config
find_package(gRPC CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
# libssl-dev: SHA-256 (tile spool, blob hashes), HMAC (worker sessions), RAND_bytes (lease ids).
find_package(OpenSSL REQUIRED)
# Debian 12's OpenImageIO config lists /usr/include/opencv4 even when OpenCV is not installed;
# CMake refuses imported targets with missing include paths, so drop the ones that do not exist.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_includes EXCLUDE REGEX "opencv4")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
                                                          "${_oiio_includes}")
# Where the build tree puts the image module (renderer/CMakeLists.txt): the install layout's
# lib/tessera, relative to build/node/ and build/tests/ as to <prefix>/bin/.
set(TESSERA_MODULE_BUILD_DIR ${PROJECT_BINARY_DIR}/lib/tessera)
find_package(GTest REQUIRED)
find_package(benchmark CONFIG REQUIRED)

# Each library globs the .cpp files of its own folder (one concept per file).
# Usage: tessera_library(NAME DIR DEPS dep1 dep2 ...)
function(tessera_library name dir)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(_srcs)
    add_library(${name} STATIC ${_srcs})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

add_subdirectory(proto)
add_subdirectory(renderer)
add_subdirectory(scheduler)
add_subdirectory(node)
add_subdirectory(python)  # the Python client package, generated from proto/

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
