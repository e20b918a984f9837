# pytest of the Python client (python/tessera) against a real `tessera master` and worker on
# 127.0.0.1, through Debian's python3-pytest, python3-grpcio and python3-protobuf (ctest -L python).
find_program(TESSERA_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME python_client COMMAND ${TESSERA_SYSTEM_PYTHON3} -m pytest -q -p no:cacheprovider
                                    ${CMAKE_CURRENT_SOURCE_DIR})
set(_environment PYTHONPATH=${PROJECT_BINARY_DIR}/python TESSERA_BINARY=$<TARGET_FILE:tessera>
                 TESSERA_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1)
set_tests_properties(python_client PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT
                                              "${_environment}")
