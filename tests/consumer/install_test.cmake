# install_test: installs the library (component "library") from the build tree into a fresh
# prefix, then builds tests/consumer twice against it, once with find_package(gesim) and once
# with a plain compile from `pkg-config --cflags --libs gesim`, and runs both on a model file.
#   cmake -DBUILD_DIR=... -DWORK_DIR=... -DSOURCE_DIR=... -DMODEL=... -DVERSION=...
#         -DCXX=... -DGENERATOR=... [-DLAUNCHER=...] -P install_test.cmake

cmake_minimum_required(VERSION 3.25)

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_test: ${step} failed (${rc}):\n${ARGN}\n${out}")
  endif()
  message(STATUS "install_test: ${step}: ok")
  set(output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

# A preset that builds only some targets (tsan) may not have built every library yet.
run("building the libraries" ${CMAKE_COMMAND} --build ${BUILD_DIR} --target gesim_libraries)
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --component library
    --prefix ${prefix})
# Private headers (*_internal.h, cmake/GesimHelpers.cmake) stay out of the package.
file(GLOB_RECURSE private_headers ${prefix}/*_internal.h)
if(private_headers)
  message(FATAL_ERROR "install_test: private headers were installed: ${private_headers}")
endif()

set(launcher)
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configuring the consumer with find_package(gesim)"
    ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX} ${launcher})
run("building the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("running the consumer" ${WORK_DIR}/build/four_bar_consumer ${MODEL} ${VERSION})
message(STATUS "${output}")

# The same program from a plain compile line.
find_program(PKG_CONFIG pkg-config REQUIRED)
file(GLOB pc_file ${prefix}/*/pkgconfig/gesim.pc ${prefix}/*/*/pkgconfig/gesim.pc)
if(NOT pc_file)
  message(FATAL_ERROR "install_test: no gesim.pc under ${prefix}")
endif()
get_filename_component(pc_dir ${pc_file} DIRECTORY)
set(ENV{PKG_CONFIG_PATH} ${pc_dir})
run("pkg-config --cflags --libs gesim" ${PKG_CONFIG} --cflags --libs gesim)
string(STRIP "${output}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
run("compiling the consumer with pkg-config's flags"
    ${CXX} ${SOURCE_DIR}/four_bar_consumer.cc -o ${WORK_DIR}/four_bar_consumer_pc ${flags})
run("running the pkg-config consumer" ${WORK_DIR}/four_bar_consumer_pc ${MODEL} ${VERSION})
file(REMOVE_RECURSE ${WORK_DIR})
