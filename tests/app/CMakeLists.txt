# The editor application driven headlessly: EditorApp in an EGL context with ImGui's OpenGL3
# backend, input simulated through ImGui's IO (no window system, DISPLAY unset).
file(GLOB LAPEDIT_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
function(lapedit_app_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lapedit_app lapedit_test_support GTest::gtest_main)
  lapedit_test_paths(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 ENVIRONMENT "DISPLAY=;LAPEDIT_STATE_DIR=${CMAKE_CURRENT_BINARY_DIR}/state")
endfunction()
if(LAPEDIT_UNITY_TESTS)
  # One program from unity sources (tests/CMakeLists.txt).
  lapedit_app_test(test_group_app ${LAPEDIT_APP_TESTS})
  set_target_properties(test_group_app PROPERTIES UNITY_BUILD ON)
else()
  foreach(src ${LAPEDIT_APP_TESTS})
    get_filename_component(name ${src} NAME_WE)
    lapedit_app_test(${name} ${src})
  endforeach()
endif()
