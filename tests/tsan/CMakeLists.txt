# ThreadSanitizer build of the SolveService test, run by ctest with the other tests.
#
# test_solve_service_tsan compiles engine/edit/solve_service.cpp and
# tests/unit/test_solve_service.cpp (a fake solver factory: no CHOLMOD, no geometry sources,
# only header-only Eigen) with -fsanitize=thread, so the worker thread, the UI-thread calls and
# shutdown run under TSan. halt_on_error makes the first race report fail the test (exit 66).
# Off with -DLAPEDIT_TSAN_TESTS=OFF, and skipped when the compiler cannot build with TSan.
# When setarch can disable ASLR here, the test runs under `setarch <arch> -R`: GCC 12's TSan
# aborts with "unexpected memory mapping" on kernels with vm.mmap_rnd_bits above 28.
# Run it alone with `ctest -R tsan`. It compiles in about 13 s of CPU (two files, ccache'd).
option(LAPEDIT_TSAN_TESTS "Build and run the SolveService test under ThreadSanitizer" ON)
if(NOT LAPEDIT_TSAN_TESTS)
  return()
endif()

include(CheckCXXSourceCompiles)
include(CMakePushCheckState)
cmake_push_check_state(RESET)
set(CMAKE_REQUIRED_FLAGS -fsanitize=thread)
set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=thread)
set(CMAKE_REQUIRED_LIBRARIES Threads::Threads)
check_cxx_source_compiles([[
#include <thread>
int main() { std::thread t([] {}); t.join(); return 0; }
]] LAPEDIT_HAVE_TSAN)
cmake_pop_check_state()
if(NOT LAPEDIT_HAVE_TSAN)
  message(STATUS "lapedit: the compiler cannot build with -fsanitize=thread; no TSan test")
  return()
endif()

add_executable(test_solve_service_tsan
  ${PROJECT_SOURCE_DIR}/engine/edit/solve_service.cpp
  ${PROJECT_SOURCE_DIR}/tests/unit/test_solve_service.cpp)
target_include_directories(test_solve_service_tsan PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(test_solve_service_tsan PRIVATE -fsanitize=thread -g -O1
                                                       ${LAPEDIT_WARNINGS})
target_link_options(test_solve_service_tsan PRIVATE -fsanitize=thread)
target_link_libraries(test_solve_service_tsan PRIVATE Eigen3::Eigen Threads::Threads
                                                      GTest::gtest_main)

set(launcher)
find_program(LAPEDIT_SETARCH setarch)
if(LAPEDIT_SETARCH)
  execute_process(COMMAND uname -m OUTPUT_VARIABLE arch OUTPUT_STRIP_TRAILING_WHITESPACE)
  # personality(ADDR_NO_RANDOMIZE) is refused in some containers: then run directly.
  execute_process(COMMAND ${LAPEDIT_SETARCH} ${arch} -R true RESULT_VARIABLE setarch_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(setarch_rc EQUAL 0)
    set(launcher ${LAPEDIT_SETARCH} ${arch} -R)
  endif()
endif()

# One ctest entry for the whole suite (gtest discovery would run the TSan binary at build time).
add_test(NAME test_solve_service_tsan COMMAND ${launcher} $<TARGET_FILE:test_solve_service_tsan>)
set_tests_properties(test_solve_service_tsan PROPERTIES
  ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1"
  TIMEOUT 600)
