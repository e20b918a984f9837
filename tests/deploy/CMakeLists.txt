# Deploy checks: the Kubernetes manifests, systemd units and compose file against the built binary, and the
# `tessera health` verb. Python 3 with PyYAML (Debian: python3-yaml, in install-deps.sh).
find_program(TESSERA_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(TESSERA_PYTHON3 python3)
if(NOT TESSERA_PYTHON3)
  message(WARNING "python3 not found: the deploy tests are not registered")
  return()
endif()
set(_deploy ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME deploy_health COMMAND ${TESSERA_PYTHON3} ${_deploy}/health_test.py
                                    --binary $<TARGET_FILE:tessera>)
add_test(NAME deploy_kubernetes
         COMMAND ${TESSERA_PYTHON3} ${_deploy}/check_kubernetes.py --binary $<TARGET_FILE:tessera>
                 --manifests ${PROJECT_SOURCE_DIR}/deploy/kubernetes
                 --docs ${PROJECT_SOURCE_DIR}/docs/DEPLOY.md)
add_test(NAME deploy_systemd
         COMMAND ${TESSERA_PYTHON3} ${_deploy}/check_systemd.py --binary $<TARGET_FILE:tessera>
                 --units ${PROJECT_SOURCE_DIR}/deploy/systemd)
add_test(NAME deploy_compose
         COMMAND ${TESSERA_PYTHON3} ${_deploy}/check_compose.py --binary $<TARGET_FILE:tessera>
                 --compose ${PROJECT_SOURCE_DIR}/deploy/compose.yaml)
set_tests_properties(deploy_health deploy_kubernetes deploy_systemd deploy_compose PROPERTIES LABELS deploy
                     TIMEOUT 300)
