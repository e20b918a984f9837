# The `tessera` Python package, assembled in the build tree (build/python/tessera): the
# hand-written client layer copied from here, and tessera/v1/*_pb2.py and *_pb2_grpc.py generated
# from proto/ by protoc and Debian's grpc_python_plugin (protobuf-compiler-grpc), so the client
# always follows the schema the C++ side is built from. Nothing generated is committed.
find_program(GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)
set(_proto_root ${PROJECT_SOURCE_DIR}/proto)
file(GLOB_RECURSE _protos CONFIGURE_DEPENDS ${_proto_root}/tessera/v1/*.proto)
set(_outputs)
foreach(_proto ${_protos})
  file(RELATIVE_PATH _rel ${_proto_root} ${_proto})
  string(REGEX REPLACE "\\.proto$" "" _base ${_rel})
  set(_generated ${CMAKE_CURRENT_BINARY_DIR}/${_base}_pb2.py)
  file(STRINGS ${_proto} _has_service REGEX "^service ")
  if(_has_service)
    list(APPEND _generated ${CMAKE_CURRENT_BINARY_DIR}/${_base}_pb2_grpc.py)
  endif()
  set(_grpc_out)
  if(_has_service)
    set(_grpc_out --grpc_python_out=${CMAKE_CURRENT_BINARY_DIR}
                  --plugin=protoc-gen-grpc_python=${GRPC_PYTHON_PLUGIN})
  endif()
  add_custom_command(
    OUTPUT ${_generated}
    COMMAND ${Protobuf_PROTOC_EXECUTABLE} -I ${_proto_root} --python_out=${CMAKE_CURRENT_BINARY_DIR}
            ${_grpc_out} ${_proto}
    DEPENDS ${_proto}
    COMMENT "protoc (Python) ${_rel}")
  list(APPEND _outputs ${_generated})
endforeach()
set(_v1_init ${CMAKE_CURRENT_BINARY_DIR}/tessera/v1/__init__.py)
add_custom_command(OUTPUT ${_v1_init}
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/tessera/v1
                   COMMAND ${CMAKE_COMMAND} -E touch ${_v1_init})
list(APPEND _outputs ${_v1_init})
file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tessera/*.py)
# A module deleted from python/tessera goes from the build tree too (the glob above reconfigures
# when the set of sources changes), so nothing imports a stale copy.
file(GLOB _copies ${CMAKE_CURRENT_BINARY_DIR}/tessera/*.py)
foreach(_copy ${_copies})
  get_filename_component(_name ${_copy} NAME)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tessera/${_name})
    file(REMOVE ${_copy})
  endif()
endforeach()
foreach(_source ${_sources})
  get_filename_component(_name ${_source} NAME)
  set(_copy ${CMAKE_CURRENT_BINARY_DIR}/tessera/${_name})
  add_custom_command(OUTPUT ${_copy} COMMAND ${CMAKE_COMMAND} -E copy ${_source} ${_copy}
                     DEPENDS ${_source})  # copy creates the directory
  list(APPEND _outputs ${_copy})
endforeach()
add_custom_target(tessera_python ALL DEPENDS ${_outputs})
