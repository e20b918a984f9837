# The web monitor in a real browser: headless Chromium driven by Selenium (Debian's chromium,
# chromium-driver and python3-selenium, in install-deps.sh) against a master and a worker on
# loopback. TESSERA_MONITOR_SCREENSHOTS=DIR saves what the browser showed (docs/monitor-*.png).
find_program(TESSERA_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(TESSERA_PYTHON3 python3)
if(NOT TESSERA_PYTHON3)
  message(WARNING "python3 not found: the web monitor test is not registered")
  return()
endif()
add_test(NAME monitor_browser
         COMMAND ${TESSERA_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/monitor_test.py
                 --binary $<TARGET_FILE:tessera> --scene ${PROJECT_SOURCE_DIR}/scenes/spheres-point-lights.txtpb)
set_tests_properties(monitor_browser PROPERTIES LABELS monitor TIMEOUT 600)
