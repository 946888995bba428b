# The installed package (docs/architecture.md, "The installed library"): the umbrella target
# gesim::gesim, the CMake package files, the pkg-config file, and the module graph that
# module_graph_test checks against docs/architecture.md. Included at the end of the top
# CMakeLists.txt, once every module and application target exists.

get_property(gesim_libraries GLOBAL PROPERTY GESIM_LIBRARIES)

# gesim::gesim: the whole library in one name, for consumers and the applications alike.
add_library(gesim_umbrella INTERFACE)
set_target_properties(gesim_umbrella PROPERTIES EXPORT_NAME gesim)
target_link_libraries(gesim_umbrella INTERFACE ${gesim_libraries})
add_library(gesim::gesim ALIAS gesim_umbrella)
install(TARGETS gesim_umbrella EXPORT gesimTargets COMPONENT library)

# Every library, so that the install test can build what it installs in a preset that builds
# only some targets (tsan).
add_custom_target(gesim_libraries)
add_dependencies(gesim_libraries ${gesim_libraries})

# Exported targets: gesim::gesim, gesim::core, gesim::model, ...
install(EXPORT gesimTargets NAMESPACE gesim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gesim
        COMPONENT library)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/gesimConfig.cmake.in ${PROJECT_BINARY_DIR}/gesimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gesim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gesimConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gesimConfig.cmake ${PROJECT_BINARY_DIR}/gesimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gesim COMPONENT library)

# The gesim modules target `target` links directly (PUBLIC and PRIVATE), as gesim_NAME targets.
function(gesim_module_links target out)
  get_target_property(links ${target} LINK_LIBRARIES)
  set(result)
  foreach(link IN LISTS links)
    if(TARGET ${link})
      get_target_property(aliased ${link} ALIASED_TARGET)
      if(aliased)
        set(link ${aliased})
      endif()
      if(link IN_LIST gesim_libraries)
        list(APPEND result ${link})
      endif()
    endif()
  endforeach()
  list(REMOVE_DUPLICATES result)
  set(${out} ${result} PARENT_SCOPE)
endfunction()

# --- pkg-config: gesim.pc --------------------------------------------------------------------
# The libraries are static, so `pkg-config --libs gesim` names every gesim library, dependents
# first, then what they link: library files by path, the imported targets through Requires.
set(gesim_pc_order)
function(gesim_pc_visit lib)
  if(lib IN_LIST gesim_pc_done)
    return()
  endif()
  list(APPEND gesim_pc_done ${lib})
  set(gesim_pc_done ${gesim_pc_done} PARENT_SCOPE)
  gesim_module_links(${lib} deps)
  foreach(dep IN LISTS deps)
    gesim_pc_visit(${dep})
    set(gesim_pc_done ${gesim_pc_done} PARENT_SCOPE)
    set(gesim_pc_order ${gesim_pc_order} PARENT_SCOPE)
  endforeach()
  # Post-order: a library comes after everything it links; reversed below.
  list(APPEND gesim_pc_order ${lib})
  set(gesim_pc_order ${gesim_pc_order} PARENT_SCOPE)
endfunction()
set(gesim_pc_done)
foreach(lib IN LISTS gesim_libraries)
  gesim_pc_visit(${lib})
endforeach()
list(REVERSE gesim_pc_order)

# The imported targets the libraries link and the pkg-config modules that stand for them.
set(gesim_pc_requires_Eigen3::Eigen eigen3)
set(gesim_pc_requires_yaml-cpp yaml-cpp)
set(gesim_pc_requires_PkgConfig::CAIRO cairo)
set(gesim_pc_requires_PkgConfig::HDF5 hdf5)
set(gesim_pc_requires_nlohmann_json::nlohmann_json nlohmann_json)
set(gesim_pc_requires_MPI::MPI_CXX ompi-c)
set(gesim_pc_libs)
set(gesim_pc_external)
set(gesim_pc_requires)
set(gesim_pc_cflags)
foreach(lib IN LISTS gesim_pc_order)
  get_target_property(output_name ${lib} OUTPUT_NAME)
  list(APPEND gesim_pc_libs "-l${output_name}")
  get_target_property(definitions ${lib} INTERFACE_COMPILE_DEFINITIONS)
  foreach(definition IN LISTS definitions)
    if(definition)
      list(APPEND gesim_pc_cflags "-D${definition}")
    endif()
  endforeach()
  get_target_property(links ${lib} LINK_LIBRARIES)
  foreach(link IN LISTS links)
    if(link STREQUAL "gesim_options")
      get_target_property(options gesim_options INTERFACE_LINK_OPTIONS)
      if(options)
        list(APPEND gesim_pc_external ${options})
      endif()
    elseif(DEFINED gesim_pc_requires_${link})
      list(APPEND gesim_pc_requires ${gesim_pc_requires_${link}})
    elseif(link MATCHES "::" OR TARGET ${link})
      # An imported target (some are visible only in their module's folder) or a gesim library.
      if(NOT link MATCHES "^gesim(::|_)")
        message(FATAL_ERROR "gesim.pc: ${lib} links ${link}: add its pkg-config module to "
                            "cmake/GesimPackage.cmake (gesim_pc_requires_...)")
      endif()
    elseif(IS_ABSOLUTE "${link}" OR link MATCHES "^-")
      list(APPEND gesim_pc_external ${link})
    elseif(link)
      list(APPEND gesim_pc_external "-l${link}")
    endif()
  endforeach()
endforeach()
# A library file several modules link is named once, at its last place.
list(REVERSE gesim_pc_external)
list(REMOVE_DUPLICATES gesim_pc_external)
list(REVERSE gesim_pc_external)
list(REMOVE_DUPLICATES gesim_pc_requires)
list(REMOVE_DUPLICATES gesim_pc_cflags)
list(JOIN gesim_pc_libs " " GESIM_PC_LIBS)
list(JOIN gesim_pc_external " " GESIM_PC_LIBS_EXTERNAL)
list(JOIN gesim_pc_requires " " GESIM_PC_REQUIRES)
list(JOIN gesim_pc_cflags " " GESIM_PC_CFLAGS)
# ${pcfiledir}-relative, so that the file is right wherever `cmake --install --prefix` puts it.
file(RELATIVE_PATH GESIM_PC_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" GESIM_PC_PREFIX "${GESIM_PC_PREFIX}")
configure_file(cmake/gesim.pc.in ${PROJECT_BINARY_DIR}/gesim.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/gesim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT library)

# --- The module graph ------------------------------------------------------------------------
# One line per module and application: "NAME → DEP, DEP" (its direct gesim dependencies, sorted),
# the format of the block in docs/architecture.md that module_graph_test compares it with.
set(gesim_graph_lines)
function(gesim_graph_node node)
  set(deps)
  foreach(target IN LISTS ARGN)
    gesim_module_links(${target} links)
    foreach(link IN LISTS links)
      string(REGEX REPLACE "^gesim_" "" name ${link})
      list(APPEND deps ${name})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES deps)
  list(SORT deps)
  list(JOIN deps ", " text)
  if(text STREQUAL "")
    set(text "—")
  endif()
  set(gesim_graph_lines ${gesim_graph_lines} "${node} → ${text}" PARENT_SCOPE)
endfunction()
foreach(lib IN LISTS gesim_libraries)
  string(REGEX REPLACE "^gesim_" "" name ${lib})
  gesim_graph_node(${name} ${lib})
endforeach()
gesim_graph_node(apps/gesim gesim)
# The studio is configured only where Qt 6 is found; the check then skips its line.
if(TARGET gesim_studio_widgets)
  gesim_graph_node(apps/studio gesim_studio_widgets gesim_studio)
endif()
list(SORT gesim_graph_lines)
list(JOIN gesim_graph_lines "\n" gesim_graph_text)
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/module_graph.txt CONTENT "${gesim_graph_text}\n" @ONLY)
if(GESIM_BUILD_TESTS)
  # The optional modules this build left out (no MPI: no distributed).
  set(gesim_graph_not_built)
  if(NOT TARGET gesim_distributed)
    list(APPEND gesim_graph_not_built distributed)
  endif()
  add_test(NAME module_graph_test
           COMMAND ${CMAKE_COMMAND} -DGRAPH=${PROJECT_BINARY_DIR}/module_graph.txt
                   "-DNOT_BUILT=${gesim_graph_not_built}"
                   -DDOC=${PROJECT_SOURCE_DIR}/docs/architecture.md
                   -P ${PROJECT_SOURCE_DIR}/cmake/CheckModuleGraph.cmake)
  set_tests_properties(module_graph_test PROPERTIES LABELS unit)
endif()
