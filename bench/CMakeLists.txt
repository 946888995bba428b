# The Google Benchmark executables (never tests; docs/performance.md). The code `gesim bench`
# runs is the library gesim_bench (src/gesim/bench/).
gesim_add_benchmark(kinematics_benchmark SOURCES kinematics_benchmark.cc
                    DEPS gesim::kinematics gesim::mechanisms)
# Time per group per routine for every backend (docs/synthetic.md).
gesim_add_benchmark(synthetic_routines_benchmark SOURCES synthetic_routines_benchmark.cc
                    DEPS gesim::synthetic gesim::linalg)
# The studio graph layout's speed on 100- and 400-node DAGs. Its own copy of dag_layout.cc,
# which is plain C++: the benchmark needs no Qt.
gesim_add_benchmark(dag_layout_benchmark
                    SOURCES dag_layout_benchmark.cc ${PROJECT_SOURCE_DIR}/apps/studio/dag_layout.cc)
if(TARGET dag_layout_benchmark)
  target_include_directories(dag_layout_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/apps/studio)
endif()
# A design study over 1 and 2 threads, and one variant alone (docs/design-studies.md).
gesim_add_benchmark(design_study_benchmark SOURCES design_study_benchmark.cc
                    DEPS gesim::run gesim::mechanisms gesim::model)
# One time step of distributed levels against group size, under `mpirun -n K`
# (docs/scaling.md, "Distributed levels"); only where gesim was built with MPI.
if(TARGET gesim_distributed)
  gesim_add_benchmark(distributed_levels_benchmark SOURCES distributed_levels_benchmark.cc
                      DEPS gesim::distributed gesim::exec nlohmann_json::nlohmann_json)
endif()

# The streaming CSV trajectory writer in MB/s (docs/performance.md, "Trajectory output").
gesim_add_benchmark(trajectory_writer_benchmark SOURCES trajectory_writer_benchmark.cc
                    DEPS gesim::output)
# One frame of the studio's mechanism view with 10 000 points and links (QPainter into an
# offscreen QImage); only when the studio is built (Qt 6).
if(TARGET gesim_studio_widgets)
  gesim_add_benchmark(mechanism_view_benchmark SOURCES mechanism_view_benchmark.cc
                      DEPS gesim_studio_widgets)
endif()

# The default backend (auto) against dense-small and sparse-klu on the leg-driven Stewart
# platform (docs/performance.md, "The auto backend").
gesim_add_benchmark(backend_choice_benchmark SOURCES backend_choice_benchmark.cc
                    DEPS gesim::exec gesim::mechanisms gesim::kinematics gesim::linalg)

# The HDF5 trajectory writer (uncompressed, deflate 1) beside CSV, in MB/s of numbers
# (docs/performance.md, "Trajectory output").
gesim_add_benchmark(trajectory_hdf5_benchmark SOURCES trajectory_hdf5_benchmark.cc
                    DEPS gesim::output gesim::core)

# The executor's step loop against Simulation::Step(), routines untimed, timed every step and
# sampled (docs/performance.md, "One loop").
gesim_add_benchmark(run_loop_benchmark SOURCES run_loop_benchmark.cc
                    DEPS gesim::exec gesim::mechanisms gesim::kinematics)
