# wheelset-mpi-study: a design study split over MPI ranks (Open MPI), OpenMP threads inside each
# rank, gathered on rank 0. Linked without Ipopt (whose sequential MUMPS exports dummy MPI
# symbols): only the evaluation library.
find_package(MPI REQUIRED COMPONENTS CXX)
add_executable(wheelset-mpi-study wheelset_mpi_study.cpp)
target_link_libraries(wheelset-mpi-study PRIVATE MPI::MPI_CXX wheelset_cli_common)
