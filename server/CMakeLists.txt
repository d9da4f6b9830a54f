# server: the gRPC service (wheelset-server) over the library. See README.md in this folder.
find_package(Threads REQUIRED)
find_package(gRPC CONFIG REQUIRED)  # gRPC::grpc++_reflection (imported targets are per directory)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)  # libcrypto: SHA-256 of the users' tokens (users.hpp)

# The job bodies and the workers' side of the frames: no store, no gRPC (the job workers link
# this; object files are taken from a static library only when referenced, so the Ceres side,
# job_runner.cpp, and the Ipopt side, job_optimise.cpp, each reach one worker only).
# The requests' translation into the library's problems (translate.hpp), also linked by the
# `wheelset` program to print a job's result from its stored request (job get|watch).
add_library(wheelset_request_translate src/translate.cpp src/analysis_translate.cpp)
target_include_directories(wheelset_request_translate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wheelset_request_translate PUBLIC wheelset_proto wheelset_proto_convert wheelset_optimiser wheelset_solver)
add_library(wheelset_job_runner
  src/evaluation.cpp src/job_runner.cpp src/job_optimise.cpp
  src/job_frame.cpp src/job_failure.cpp src/worker_session.cpp src/mpi_study.cpp src/child_process.cpp)
target_include_directories(wheelset_job_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wheelset_job_runner PUBLIC wheelset_request_translate wheelset_proto wheelset_proto_convert wheelset_optimiser
                      wheelset_solver)
# The model version (part of every evaluation-cache key and of every result) is the solver's,
# wheelset::modelVersion() (solver/include/wheelset/case/version.hpp).

# Everything but main(), so that the tests (tests/server) link the same code.
add_library(wheelset_server_core
  src/job_store.cpp src/executor.cpp src/job_manager.cpp src/job_request.cpp src/job_cache.cpp src/store_evaluation_cache.cpp
  src/worker_process.cpp src/service.cpp src/analysis_service.cpp src/compute_slots.cpp src/budget.cpp
  src/sqlite_statement.cpp src/store_schema.cpp src/store_cache.cpp src/store_maintenance.cpp src/store_lock.cpp
  src/result_reader.cpp src/result_chunks.cpp src/log.cpp src/users.cpp src/authorisation.cpp)
target_include_directories(wheelset_server_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The server's flags from a file (--config) and its TLS credentials (--tls-cert ...).
target_sources(wheelset_server_core PRIVATE src/server_config.cpp src/tls_credentials.cpp)
target_link_libraries(wheelset_server_core PUBLIC wheelset_job_runner SQLite::SQLite3 OpenSSL::Crypto)
target_compile_definitions(wheelset_server_core PRIVATE WHEELSET_SERVER_VERSION="wheelset-server ${PROJECT_VERSION}")
# The libraries the server reports (--version, GetModelInfo), in one place.
target_sources(wheelset_server_core PRIVATE src/server_libraries.cpp)
# A refused call's field as trailing metadata (service.cpp sets it, the HTTP gateway reads it).
target_sources(wheelset_server_core PRIVATE src/invalid_field.cpp)

# The dashboard and its JSON API (--http): cpp-httplib (Debian's compiled library, OpenSSL on)
# in front of the service's in-process channel (src/http_gateway.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_sources(wheelset_server_core PRIVATE
  src/http_gateway.cpp src/http_job_routes.cpp src/http_study_routes.cpp src/http_study_table.cpp src/http_table_cache.cpp
  src/http_router.cpp src/http_request.cpp src/http_rpc.cpp
  src/http_status.cpp src/http_events.cpp src/http_job_result.cpp src/http_static.cpp src/http_guard.cpp src/http_body.cpp)
# zlib: the gateway gzips its answers itself (http_body.hpp: httplib's brotli is too slow).
find_package(ZLIB REQUIRED)
target_link_libraries(wheelset_server_core PUBLIC PkgConfig::HTTPLIB ZLIB::ZLIB)
# The dashboard's files when --dashboard-dir is not given and nothing is installed beside the
# program: the build tree's assembled site (clients/dashboard).
set_property(SOURCE src/http_static.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             WHEELSET_BUILD_DASHBOARD_DIR="${CMAKE_BINARY_DIR}/clients/dashboard/site")

# The job workers (worker_session.hpp), one per running job, found next to wheelset-server.
# Ipopt and Ceres apart (Debian's Ceres links GPL-2+ SuiteSparse, Debian's Ipopt is CPL/EPL):
# --as-needed drops the shared libraries a worker does not reference, which
# tests/e2e/worker_libraries.py checks with ldd.
add_executable(wheelset-job-worker src/job_worker_main.cpp)
target_link_libraries(wheelset-job-worker PRIVATE wheelset_job_runner)
add_executable(wheelset-optimise-worker src/optimise_worker_main.cpp)
target_link_libraries(wheelset-optimise-worker PRIVATE wheelset_job_runner)
foreach(worker wheelset-job-worker wheelset-optimise-worker)
  target_link_options(${worker} PRIVATE -Wl,--as-needed)
endforeach()

add_executable(wheelset-server src/main.cpp src/users_command.cpp)
target_link_libraries(wheelset-server PRIVATE wheelset_server_core gRPC::grpc++_reflection)
# The server starts the workers: build them with it.
add_dependencies(wheelset-server wheelset-job-worker wheelset-optimise-worker)
