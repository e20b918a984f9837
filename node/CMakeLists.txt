# node: the process, folder by role. cli/ (verbs and options, the client, the local farm),
# master/ (services, core, job intake), worker/ (the worker loop and its backend), tradeoff/
# (the speed/accuracy tooling and presets), common/ (auth, credentials, hashes, blobs, paths).
file(GLOB_RECURSE _node_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER _node_srcs EXCLUDE REGEX ".*/cli/main\\.cpp$")
add_library(tessera_node STATIC ${_node_srcs})
target_include_directories(tessera_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_node PUBLIC tessera_renderer tessera_scheduler CLI11::CLI11
                      spdlog::spdlog OpenSSL::Crypto)  # blob hashes, worker session HMAC
if(TARGET tessera_grpc)
  # grpc++_reflection (Debian's libgrpc++-dev): the master serves gRPC server reflection.
  target_link_libraries(tessera_node PUBLIC tessera_grpc gRPC::grpc++_reflection)
endif()
# prometheus-cpp-dev (Debian): the metrics' types and text format; civetweb (its HTTP server,
# a dependency of that package) serves /metrics behind the client token.
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(civetweb CONFIG REQUIRED)
target_link_libraries(tessera_node PUBLIC prometheus-cpp::core civetweb::civetweb-cpp)
add_executable(tessera cli/main.cpp)
target_link_libraries(tessera PRIVATE tessera_node)
install(TARGETS tessera RUNTIME DESTINATION bin)  # the image module: lib/tessera (renderer/)
