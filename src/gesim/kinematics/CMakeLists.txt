# The natural-coordinate kinematics engine: compiled systems, Newton-Raphson per group,
# velocities and accelerations, and the numerical coherence check.
gesim_add_library(kinematics
                  SOURCES motion_law.cc system.cc decomposition.cc simulation.cc model_check_numeric.cc
                  DEPS gesim::core gesim::model gesim::linalg
                  PRIVATE_DEPS Eigen3::Eigen)
gesim_add_test(kinematics_test
               SOURCES motion_law_test.cc system_test.cc simulation_test.cc
                       model_check_numeric_test.cc
               DEPS gesim::kinematics)
gesim_add_test(kinematics_backends_test SOURCES simulation_backends_test.cc
               DEPS gesim::kinematics gesim::mechanisms gesim::linalg)
# Mechanisms built with the generators' ModelBuilder: assembly modes, redundant constraints.
gesim_add_test(kinematics_models_test
               SOURCES simulation_assembly_test.cc simulation_redundancy_test.cc
               DEPS gesim::kinematics gesim::mechanisms Eigen3::Eigen)
# Against the built-in mechanisms' hand-written groups.
gesim_add_test(kinematics_decomposition_test SOURCES decomposition_test.cc
               DEPS gesim::kinematics gesim::mechanisms)
# Its own binary: gesim_allocation_counter replaces the global operator new.
gesim_add_test(kinematics_allocation_test SOURCES simulation_allocation_test.cc
               DEPS gesim::kinematics gesim_allocation_counter)
