# The results database (DESIGN.md §6, docs/database.md): SQLite through its C API.
# SQLite stays private (no header of database.h names a SQLite type) and is linked by its file
# path, so the exported gesim::store needs no find_dependency for it.
find_package(SQLite3 REQUIRED)

gesim_add_library(store
  SOURCES sqlite_connection.cc database.cc results_reader.cc
  DEPS gesim::core
  PRIVATE_DEPS ${SQLite3_LIBRARIES})
target_include_directories(gesim_store PRIVATE ${SQLite3_INCLUDE_DIRS})

gesim_add_test(store_test
  SOURCES sqlite_connection_test.cc database_test.cc database_resume_test.cc
          database_doc_test.cc database_read_only_test.cc results_reader_test.cc
  DEPS gesim::store ${SQLite3_LIBRARIES})
if(TARGET store_test)
  target_include_directories(store_test PRIVATE ${SQLite3_INCLUDE_DIRS})
  target_compile_definitions(store_test PRIVATE
                             GESIM_STORE_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/store_test_tmp")
endif()
