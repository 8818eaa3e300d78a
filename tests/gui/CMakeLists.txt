# GUI tests: the real lapedit window under Xvfb, driven with X input (xdotool). Each binary
# re-executes itself under `xvfb-run -a` when run by hand; ctest wraps it explicitly. Label
# "xvfb" (ctest -LE xvfb skips them); RUN_SERIAL because they move the pointer of their own X
# server and time their input events, which a loaded machine stretches.
find_program(LAPEDIT_XVFB_RUN xvfb-run)
find_program(LAPEDIT_XDOTOOL xdotool)

# The driver (X input, processes, main) compiled once for the four programs.
add_library(lapedit_gui_driver STATIC gui_driver.cpp)
target_link_libraries(lapedit_gui_driver PUBLIC lapedit_app lapedit_test_support GTest::gtest)
lapedit_test_paths(lapedit_gui_driver)
target_compile_options(lapedit_gui_driver PRIVATE ${LAPEDIT_WARNINGS})

foreach(name test_gui_smoke test_gui_e2e test_gui_recovery test_polygon_gui)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE lapedit_gui_driver)
  lapedit_test_paths(${name})
  target_compile_options(${name} PRIVATE ${LAPEDIT_WARNINGS})
  add_dependencies(${name} lapedit)
endforeach()

# -noreset: without it the X server resets when its last client leaves, and a client that
# connects during the reset is refused ("Failed to open display"): gui_recovery kills the
# editor (the only client) and starts it again at once, so a reset would refuse it.
# -ardelay/-arinterval: no autorepeat within a test. On a loaded machine xdotool's press and
# release of a key can land further apart than the server's autorepeat delay; no test holds a
# key to repeat it, so a repeat could only add keys the test did not type.
set(LAPEDIT_XVFB_SERVER_ARGS "-screen 0 1600x1000x24 -noreset -ardelay 60000 -arinterval 60000")
if(LAPEDIT_XVFB_RUN AND LAPEDIT_XDOTOOL)
  add_test(NAME gui_smoke
    COMMAND ${LAPEDIT_XVFB_RUN} -a -s "${LAPEDIT_XVFB_SERVER_ARGS}" $<TARGET_FILE:test_gui_smoke>)
  add_test(NAME gui_e2e
    COMMAND ${LAPEDIT_XVFB_RUN} -a -s "${LAPEDIT_XVFB_SERVER_ARGS}" $<TARGET_FILE:test_gui_e2e>)
  add_test(NAME gui_recovery
    COMMAND ${LAPEDIT_XVFB_RUN} -a -s "${LAPEDIT_XVFB_SERVER_ARGS}" $<TARGET_FILE:test_gui_recovery>)
  add_test(NAME gui_polygon
    COMMAND ${LAPEDIT_XVFB_RUN} -a -s "${LAPEDIT_XVFB_SERVER_ARGS}" $<TARGET_FILE:test_polygon_gui>)
  set_tests_properties(gui_smoke gui_e2e gui_recovery gui_polygon PROPERTIES
    LABELS "xvfb;gui" RUN_SERIAL TRUE TIMEOUT 300 ENVIRONMENT "LAPEDIT_GUI_UNDER_XVFB=1")
else()
  message(WARNING "xvfb-run or xdotool not found: the GUI tests (gui_smoke, gui_e2e, gui_recovery, gui_polygon) are not registered")
endif()
