# Generated C++ for the scene schema and the farm API.
file(GLOB_RECURSE TESSERA_PROTOS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tessera/v1/*.proto)
set(_gen ${CMAKE_CURRENT_BINARY_DIR})
set(_msg_srcs)
set(_grpc_srcs)
get_target_property(GRPC_CPP_PLUGIN gRPC::grpc_cpp_plugin LOCATION)
foreach(_proto ${TESSERA_PROTOS})
  file(RELATIVE_PATH _rel ${CMAKE_CURRENT_SOURCE_DIR} ${_proto})
  string(REGEX REPLACE "\\.proto$" "" _base ${_rel})
  list(APPEND _msg_srcs ${_gen}/${_base}.pb.cc)
  add_custom_command(
    OUTPUT ${_gen}/${_base}.pb.cc ${_gen}/${_base}.pb.h
    COMMAND ${Protobuf_PROTOC_EXECUTABLE} --cpp_out=${_gen} -I ${CMAKE_CURRENT_SOURCE_DIR} ${_proto}
    DEPENDS ${_proto}
    COMMENT "protoc ${_rel}")
  # Only protos that declare a service get gRPC stubs; those live in tessera_grpc.
  file(STRINGS ${_proto} _has_service REGEX "^service ")
  if(_has_service)
    list(APPEND _grpc_srcs ${_gen}/${_base}.grpc.pb.cc)
    add_custom_command(
      OUTPUT ${_gen}/${_base}.grpc.pb.cc ${_gen}/${_base}.grpc.pb.h
      COMMAND ${Protobuf_PROTOC_EXECUTABLE} --grpc_out=${_gen} --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN}
              -I ${CMAKE_CURRENT_SOURCE_DIR} ${_proto}
      DEPENDS ${_proto}
      COMMENT "grpc ${_rel}")
  endif()
endforeach()

# Messages only: renderer and scheduler link this and never see gRPC.
add_library(tessera_proto STATIC ${_msg_srcs})
target_include_directories(tessera_proto PUBLIC ${_gen})
target_link_libraries(tessera_proto PUBLIC protobuf::libprotobuf)
target_compile_options(tessera_proto PRIVATE -w)

if(_grpc_srcs)
  add_library(tessera_grpc STATIC ${_grpc_srcs})
  target_link_libraries(tessera_grpc PUBLIC tessera_proto gRPC::grpc++)
  target_compile_options(tessera_grpc PRIVATE -w)
endif()
