# engine/render tests. GL-free executables (camera, picking, images) link no GL. The GL one
# renders headless through EGL surfaceless with DISPLAY unset and compares against
# tests/golden/render_*.png. Regenerate the goldens (then look at them before committing):
#   LAPEDIT_UPDATE_GOLDENS=1 build/tests/render/test_render_gl
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(glfw3 3.3 REQUIRED)

function(lapedit_render_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} lapedit_test_support GTest::gtest_main)
  lapedit_test_paths(${name})
  target_compile_options(${name} PRIVATE ${LAPEDIT_WARNINGS})
endfunction()

if(LAPEDIT_UNITY_TESTS)
  # The three GL-free programs as one, from unity sources (tests/CMakeLists.txt).
  add_executable(test_group_render test_render_camera.cpp test_render_picking.cpp
                                   test_render_images.cpp)
  target_link_libraries(test_group_render PRIVATE lapedit::render_core lapedit::picking
                                                  lapedit_test_support GTest::gtest_main)
  lapedit_test_paths(test_group_render)
  target_compile_options(test_group_render PRIVATE ${LAPEDIT_WARNINGS})
  set_target_properties(test_group_render PROPERTIES UNITY_BUILD ON)
  gtest_discover_tests(test_group_render DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
else()
  lapedit_render_test(test_render_camera lapedit::render_core)
  lapedit_render_test(test_render_picking lapedit::picking)
  lapedit_render_test(test_render_images lapedit::render_core)
  foreach(name test_render_camera test_render_picking test_render_images)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endforeach()
endif()
lapedit_render_test(test_render_gl lapedit::render OpenGL::OpenGL)
# Headless means no display server: the GL tests run with DISPLAY removed from the environment.
gtest_discover_tests(test_render_gl DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 LABELS "gl" ENVIRONMENT_MODIFICATION "DISPLAY=unset:")

# A real GLFW window under Xvfb: the window path blits the same offscreen image. Label "xvfb"
# (ctest -LE xvfb skips it); registered only where xvfb-run exists (third_party installs it).
lapedit_render_test(test_render_window lapedit::render OpenGL::OpenGL glfw)
find_program(LAPEDIT_XVFB_RUN xvfb-run)
if(LAPEDIT_XVFB_RUN)
  add_test(NAME render_window_under_xvfb
    COMMAND ${LAPEDIT_XVFB_RUN} -a -s "-screen 0 1024x768x24 -noreset" $<TARGET_FILE:test_render_window>)
  set_tests_properties(render_window_under_xvfb PROPERTIES LABELS "xvfb;gl" TIMEOUT 300)
else()
  message(WARNING "xvfb-run not found: the GLFW window test (render_window_under_xvfb) is not registered")
endif()

# Frame time of the headless renderer (prints figures, never gates): build/tests/render/bench_render_frame
add_executable(bench_render_frame bench_render_frame.cpp)
target_link_libraries(bench_render_frame PRIVATE lapedit::render OpenGL::OpenGL)
target_include_directories(bench_render_frame PRIVATE ${PROJECT_SOURCE_DIR})
