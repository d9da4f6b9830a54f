# server: the gRPC service (wheelset-server) over the library. See README.md in this folder.
find_package(Threads REQUIRED)
find_package(gRPC CONFIG REQUIRED)  # gRPC::grpc++_reflection (imported targets are per directory)
find_package(SQLite3 REQUIRED)

# Everything but main(), so that the tests (tests/server) link the same code.
add_library(wheelset_server_core
  src/translate.cpp src/evaluation.cpp src/job_store.cpp src/executor.cpp src/job_manager.cpp src/job_runner.cpp
  src/service.cpp src/log.cpp src/analysis_translate.cpp src/analysis_service.cpp src/compute_slots.cpp src/mpi_study.cpp src/budget.cpp
  src/sqlite_statement.cpp src/store_schema.cpp src/store_cache.cpp src/store_maintenance.cpp src/store_lock.cpp
  src/result_reader.cpp src/result_chunks.cpp)
target_include_directories(wheelset_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wheelset_server_core PUBLIC wheelset_proto wheelset_proto_convert wheelset_optimiser wheelset_solver SQLite::SQLite3)
# The model version: part of every evaluation-cache key and of every result. Bump the project
# version when the physics changes, so that cached evaluations of the old model are not reused.
target_compile_definitions(wheelset_server_core PRIVATE
  WHEELSET_MODEL_VERSION="wheelset-solver ${PROJECT_VERSION}"
  WHEELSET_SERVER_VERSION="wheelset-server ${PROJECT_VERSION}")

add_executable(wheelset-server src/main.cpp)
target_link_libraries(wheelset-server PRIVATE wheelset_server_core gRPC::grpc++_reflection)
