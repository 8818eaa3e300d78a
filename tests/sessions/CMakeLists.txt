# Replay + screenshot-diff tests: every tests/sessions/*.json is replayed by `lapedit replay`
# with DISPLAY unset and its screenshots compared with tests/golden/sessions/<session>/.
# Regenerate the goldens (then look at each one before committing), docs/testing.md:
#   LAPEDIT_UPDATE_GOLDENS=1 ctest --test-dir build -R sessions
add_executable(test_sessions test_sessions.cpp)
target_link_libraries(test_sessions PRIVATE
  lapedit::geometry lapedit::render_core nlohmann_json::nlohmann_json lapedit_test_support
  GTest::gtest_main)
lapedit_test_paths(test_sessions)
target_compile_options(test_sessions PRIVATE ${LAPEDIT_WARNINGS})
target_compile_definitions(test_sessions PRIVATE
  LAPEDIT_SESSION_OUT="${CMAKE_CURRENT_BINARY_DIR}/out"
  LAPEDIT_SESSION_FAILURES="${CMAKE_CURRENT_BINARY_DIR}/failures")
# The tests run the lapedit binary: rebuild it with them.
add_dependencies(test_sessions lapedit)
# Tests are listed when ctest runs (PRE_TEST), so a new session file needs no rebuild. Headless
# means no display server: DISPLAY is removed from the environment.
gtest_discover_tests(test_sessions TEST_PREFIX "sessions." DISCOVERY_MODE PRE_TEST NO_PRETTY_VALUES
  DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 LABELS "gl" ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
