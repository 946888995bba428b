# benchmarks
gesim_add_benchmark(kinematics_benchmark SOURCES kinematics_benchmark.cc
                    DEPS gesim::kinematics gesim::mechanisms)
