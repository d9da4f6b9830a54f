add_subdirectory(cli)
add_subdirectory(mpi)
add_subdirectory(dashboard)
