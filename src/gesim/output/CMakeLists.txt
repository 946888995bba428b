# Trajectory recording and CSV, summary JSON, SVG and PNG charts and progress reporting for the
# applications (gesim run / plot / bench and the studio).
# trajectory.h5 is written and read through HDF5's C library (libhdf5, serial).
# PNG charts are drawn and encoded by Cairo (text through FreeType and fontconfig); SVG charts are
# text written here, the viewer draws them.
gesim_add_library(output
                  SOURCES trajectory_table.cc trajectory_csv.cc trajectory_recorder.cc
                          trajectory_csv_writer.cc trajectory_writer.cc trajectory_sampling.cc
                          column_extremes.cc
                          run_statistics.cc run_summary.cc progress.cc nice_ticks.cc chart.cc
                          svg_plot.cc plot_font.cc cairo_plot.cc study_table.cc study_plot.cc
                          trajectory_positions.cc assembled_positions.cc trajectory_hdf5.cc
                          trajectory_file.cc background_trajectory_sink.cc
                  DEPS gesim::kinematics gesim::core nlohmann_json::nlohmann_json
                  PRIVATE_DEPS PkgConfig::CAIRO PkgConfig::HDF5)
target_compile_definitions(gesim_output PRIVATE GESIM_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

gesim_add_test(output_test
               SOURCES trajectory_table_test.cc trajectory_csv_test.cc trajectory_recorder_test.cc
                       trajectory_csv_writer_test.cc trajectory_writer_test.cc
                       trajectory_sampling_test.cc column_extremes_test.cc
                       run_statistics_test.cc run_summary_test.cc nice_ticks_test.cc
                       chart_test.cc svg_plot_test.cc plot_font_test.cc cairo_plot_test.cc
                       progress_test.cc study_table_test.cc study_plot_test.cc
                       trajectory_positions_test.cc assembled_positions_test.cc
                       trajectory_hdf5_test.cc trajectory_file_test.cc
                       background_trajectory_sink_test.cc
               DEPS gesim::output nlohmann_json::nlohmann_json PkgConfig::CAIRO PkgConfig::HDF5)
# Its own binary: gesim_allocation_counter replaces the global operator new.
gesim_add_test(output_allocation_test SOURCES output_allocation_test.cc
               DEPS gesim::output gesim_allocation_counter)
