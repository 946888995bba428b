# The built-in mechanisms: generators of mechanism models (docs/mechanisms.md).
gesim_add_library(mechanisms
                  SOURCES registry.cc parameters.cc builder.cc geometry.cc crank.cc stewart.cc
                          four_bar.cc n_four_bar.cc slider_crank.cc truck.cc
                  DEPS gesim::model gesim::core
                  PRIVATE_DEPS Eigen3::Eigen)

gesim_add_test(mechanisms_test
               SOURCES parameters_test.cc builder_test.cc geometry_test.cc crank_test.cc
                       four_bar_test.cc n_four_bar_test.cc slider_crank_test.cc stewart_test.cc
                       truck_test.cc registry_test.cc testing/hyper_dual_test.cc
                       testing/trajectory_test.cc
               DEPS gesim::mechanisms gesim::kinematics gesim::model Eigen3::Eigen)
