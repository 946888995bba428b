# Linear algebra: one solver interface (linear_solver.h) and its backends.
gesim_add_library(linalg SOURCES sparsity_pattern.cc linear_solver.cc dense_lu.cc DEPS gesim::core)
gesim_add_test(linalg_test SOURCES sparsity_pattern_test.cc linear_solver_test.cc dense_lu_test.cc
               DEPS gesim::linalg Eigen3::Eigen)
