configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/gesim/core/version.h @ONLY)
gesim_add_library(core SOURCES error.cc diagnostic.cc machine.cc atomic_file.cc routine_times.cc
                          sha256.cc text.cc number_text.cc)
target_include_directories(gesim_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
install(FILES ${PROJECT_BINARY_DIR}/generated/gesim/core/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gesim/core COMPONENT library)
gesim_add_test(core_test SOURCES diagnostic_test.cc machine_test.cc atomic_file_test.cc
               sha256_test.cc text_test.cc clock_test.cc number_text_test.cc
               DEPS gesim::core)

# Test binaries that prove a loop allocates nothing link this; it replaces operator new.
if(GESIM_BUILD_TESTS)
  add_library(gesim_allocation_counter OBJECT allocation_counter.cc)
  target_link_libraries(gesim_allocation_counter PRIVATE gesim_options)
  target_include_directories(gesim_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR}/src)
endif()
