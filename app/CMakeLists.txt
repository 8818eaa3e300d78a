# Executables. app/ only parses arguments and drives engine code; no algorithm lives here.
add_library(lapedit_cli STATIC
  lap/lap_options.cpp lap/lap_batch.cpp lap/lap_steps.cpp lap/lap_render.cpp lap/lap_editor.cpp)
target_include_directories(lapedit_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lapedit_cli PUBLIC lapedit::geometry lapedit::edit)
# -output_image renders through the headless render engine when the build has it.
if(TARGET lapedit_render)
  target_link_libraries(lapedit_cli PUBLIC lapedit::render)
  target_compile_definitions(lapedit_cli PUBLIC LAPEDIT_HAVE_RENDER)
endif()
target_compile_options(lapedit_cli PRIVATE ${LAPEDIT_WARNINGS})

add_executable(lap lap/main.cpp)
target_link_libraries(lap PRIVATE lapedit_cli)
target_compile_options(lap PRIVATE ${LAPEDIT_WARNINGS})

# `lapedit replay`: replay.cpp the run, replay_options its command line, replay_output the
# staging and ownership of DIR, replay_shots the images, replay_report report.json.
# `lapedit bench`: bench.cpp the command line and the run order; the rest one part each (the
# controls, the methods of the method table, the least-squares extras, the session, the
# outputs). bench_cgal and bench_ui are chosen below by what the build has.
# The editor-path rows and what they need (the controls, the figures, the targets, report.json's
# solve paths): a library of their own, compiled once for lapedit and for
# tests/unit/test_bench_editor_path.cpp.
add_library(lapedit_bench_core STATIC lapedit/bench_editor_path.cpp lapedit/bench_controls.cpp
            lapedit/bench_figures.cpp lapedit/bench_targets.cpp lapedit/replay_report.cpp)
target_include_directories(lapedit_bench_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lapedit_bench_core PUBLIC lapedit::geometry lapedit::edit)
target_compile_options(lapedit_bench_core PRIVATE ${LAPEDIT_WARNINGS})
add_executable(lapedit lapedit/main.cpp lapedit/replay.cpp lapedit/replay_options.cpp
                       lapedit/replay_output.cpp lapedit/replay_shots.cpp lapedit/bench.cpp
                       lapedit/bench_methods.cpp lapedit/bench_linear.cpp lapedit/bench_arap.cpp
                       lapedit/bench_least_squares.cpp lapedit/bench_session.cpp
                       lapedit/bench_json.cpp lapedit/bench_table.cpp
                       lapedit/bench_machine.cpp lapedit/bench_plot.cpp
                       lapedit/bench_series.cpp)
target_link_libraries(lapedit PRIVATE lapedit_bench_core lapedit::geometry lapedit::edit
                      lapedit::stb)
# `lapedit bench` measures the mesh of libcgal-demo that tests/fetch_cgal_meshes.sh unpacks.
target_compile_definitions(lapedit PRIVATE
  LAPEDIT_BENCH_MESH="${PROJECT_BINARY_DIR}/cgal-data/data/meshes/armadillo.off")
# CGAL (Debian's libcgal-dev, header-only) is the bench's ARAP reference and compiled into
# bench_cgal.cpp only; without it the bench runs without that column. The sanitizer builds turn
# it off (-DLAPEDIT_BENCH_CGAL=OFF): CGAL's headers are a large share of their compile time.
if(LAPEDIT_BENCH_CGAL)
  find_package(CGAL QUIET CONFIG)
endif()
if(CGAL_FOUND)
  target_sources(lapedit PRIVATE lapedit/bench_cgal.cpp)
  # CGAL's headers (and Boost's under them) stay in a translation unit of their own.
  set_source_files_properties(lapedit/bench_cgal.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  target_link_libraries(lapedit PRIVATE CGAL::CGAL)
  message(STATUS "lapedit bench: with CGAL ${CGAL_VERSION}")
else()
  target_sources(lapedit PRIVATE lapedit/bench_cgal_stub.cpp)
  message(STATUS "lapedit bench: CGAL not found, built without the CGAL reference")
endif()
# replay renders screenshots through the scene layer when the build has the render engine.
if(TARGET lapedit_scene)
  target_link_libraries(lapedit PRIVATE lapedit::scene)
  target_compile_definitions(lapedit PRIVATE LAPEDIT_HAVE_SCENE)
endif()
# The editor window: EditorApp (window-system independent, also driven by headless tests) and
# the GLFW main loop.
if(TARGET lapedit_ui)
  find_package(glfw3 3.3 REQUIRED)
  add_library(lapedit_app STATIC lapedit/editor_app.cpp lapedit/editor_app_files.cpp
    lapedit/gui_main.cpp)
  target_include_directories(lapedit_app PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(lapedit_app PUBLIC lapedit::ui PRIVATE glfw)
  target_compile_definitions(lapedit_app PRIVATE LAPEDIT_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
  target_compile_options(lapedit_app PRIVATE ${LAPEDIT_WARNINGS})
  target_link_libraries(lapedit PRIVATE lapedit_app)
  target_compile_definitions(lapedit PRIVATE LAPEDIT_HAVE_GUI)
  # The bench's UI-frame figure runs the editor headless.
  target_sources(lapedit PRIVATE lapedit/bench_ui.cpp)
  # lap without -batch opens the same editor.
  target_link_libraries(lap PRIVATE lapedit_app)
  target_compile_definitions(lap PRIVATE LAPEDIT_HAVE_GUI)
endif()
if(NOT TARGET lapedit_ui)
  target_sources(lapedit PRIVATE lapedit/bench_ui_stub.cpp)
endif()
target_compile_definitions(lapedit PRIVATE LAPEDIT_VERSION="${PROJECT_VERSION}")
target_compile_options(lapedit PRIVATE ${LAPEDIT_WARNINGS})

set_target_properties(lap lapedit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
