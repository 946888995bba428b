# gesim-studio: the Qt 6 desktop application (docs/studio.md). Its widgets are a small static
# library (so the tests drive the same code as the executable); main.cc only parses the command
# line. Without Qt 6 Widgets at configure time the folder is skipped, and the rest of gesim
# builds as before.

# The run worker uses no Qt: its own library, so that its test builds (and runs under
# ThreadSanitizer, the tsan preset) where Qt is absent.
add_library(gesim_studio_run_worker STATIC run_worker.cc)
target_include_directories(gesim_studio_run_worker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gesim_studio_run_worker PUBLIC gesim::run gesim::tuning gesim::model
                                                     gesim::core
                                              PRIVATE gesim_options)
gesim_add_test(studio_run_worker_test SOURCES run_worker_test.cc
               DEPS gesim_studio_run_worker gesim::mechanisms gesim::synthetic gesim::store
               LABELS threads)
if(TARGET studio_run_worker_test)
  target_compile_definitions(studio_run_worker_test PRIVATE
                             GESIM_STUDIO_RUN_WORKER_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/run_worker_test_tmp")
endif()

find_package(Qt6 COMPONENTS Widgets QUIET)
if(NOT Qt6_FOUND)
  message(STATUS "gesim: Qt 6 Widgets not found: gesim-studio is not built")
  return()
endif()
message(STATUS "gesim: gesim-studio with Qt ${Qt6_VERSION}")
# The results browser's charts (Debian 12: qt6-charts-dev, installed by scripts/bootstrap).
find_package(Qt6 REQUIRED COMPONENTS Charts)

add_library(gesim_studio_widgets STATIC
            dag_layout.cc group_graph.cc model_checker.cc model_edit_command.cc document.cc
            new_model.cc group_tree.cc scripts_form.cc scenario_form.cc graph_view.cc
            messages_panel.cc
            main_window.cc)
# The results browser (docs/studio.md, "Results").
target_sources(gesim_studio_widgets PRIVATE
               results_table_model.cc csv_export.cc timing_chart.cc
               trajectory_chart.cc results_browser.cc)
target_link_libraries(gesim_studio_widgets PUBLIC Qt6::Charts gesim::store gesim::output)
# Editing actions, element selection and the view-state file (docs/studio.md, "Editing actions").
target_sources(gesim_studio_widgets PRIVATE model_actions.cc element_text.cc element_dialog.cc
                                            view_state.cc)
# The mechanism view and its animation (docs/studio.md, "Mechanism view"): QPainter through our
# own camera, so it renders under the offscreen platform; charts export as SVG through Qt Svg.
find_package(Qt6 REQUIRED COMPONENTS Svg)
target_sources(gesim_studio_widgets PRIVATE camera.cc mechanism_scene.cc mechanism_painter.cc
                                            mechanism_view.cc animation_controller.cc
                                            mechanism_panel.cc chart_export.cc image_file.cc)
target_link_libraries(gesim_studio_widgets PUBLIC Qt6::Svg)
# Execution: runs on a worker thread through the run facade (docs/studio.md, "Execution").
target_sources(gesim_studio_widgets PRIVATE execution_panel.cc)
target_link_libraries(gesim_studio_widgets PUBLIC gesim_studio_run_worker gesim::run gesim::tuning)
# The design study (docs/studio.md, "Design study"): run::RunStudy on a worker thread.
target_sources(gesim_studio_widgets PRIVATE study_worker.cc design_study_panel.cc)
set_target_properties(gesim_studio_widgets PROPERTIES AUTOMOC ON)
target_include_directories(gesim_studio_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gesim_studio_widgets
                      PUBLIC Qt6::Widgets gesim::mechanisms gesim::synthetic gesim::kinematics
                             gesim::model gesim::core
                      PRIVATE gesim_options)

add_executable(gesim_studio main.cc)
set_target_properties(gesim_studio PROPERTIES OUTPUT_NAME gesim-studio)
target_link_libraries(gesim_studio PRIVATE gesim_studio_widgets gesim_options)
install(TARGETS gesim_studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The tests set QT_QPA_PLATFORM=offscreen themselves (studio_test_app.h), so they need no display.
gesim_add_test(studio_test
               SOURCES studio_test_app.cc dag_layout_test.cc group_graph_test.cc document_test.cc
                       scripts_form_test.cc scenario_form_test.cc new_model_test.cc
                       main_window_test.cc screenshot_test.cc
                       results_browser_test.cc
                       model_actions_test.cc element_text_test.cc edit_actions_test.cc
                       view_state_test.cc element_selection_test.cc
                       execution_panel_test.cc
                       mechanism_view_test.cc animation_test.cc chart_export_test.cc
                       edit_in_place_test.cc
                       study_worker_test.cc design_study_panel_test.cc
               DEPS gesim_studio_widgets
               LABELS display)
# The camera is plain C++: its test needs neither Qt nor a display.
gesim_add_test(studio_camera_test SOURCES camera_test.cc camera.cc)
if(TARGET studio_camera_test)
  target_include_directories(studio_camera_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()

if(TARGET studio_test)
  # The results browser's tests fill a real database by running the tuning module.
  target_link_libraries(studio_test PRIVATE gesim::tuning)
  # The execution tests check the database file itself (PRAGMA integrity_check).
  find_package(SQLite3 REQUIRED)
  target_include_directories(studio_test PRIVATE ${SQLite3_INCLUDE_DIRS})
  target_link_libraries(studio_test PRIVATE ${SQLite3_LIBRARIES})
  add_dependencies(studio_test gesim_studio)
  target_compile_definitions(studio_test PRIVATE
                             GESIM_STUDIO_EXECUTABLE="$<TARGET_FILE:gesim_studio>")
endif()
