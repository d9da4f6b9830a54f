# optimiser: identification (Ceres), design optimisation (Ipopt) and parallel evaluation
# (OpenMP) behind the project's own problem and result types. See README.md in this folder.
find_package(Ceres 2.1 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

file(GLOB WHEELSET_OPTIMISER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wheelset_optimiser ${WHEELSET_OPTIMISER_SOURCES})
target_include_directories(wheelset_optimiser PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Eigen must not start threads of its own: parallelism is ours, over independent slots.
target_compile_definitions(wheelset_optimiser PUBLIC EIGEN_DONT_PARALLELIZE)
target_link_libraries(wheelset_optimiser PUBLIC wheelset_solver OpenMP::OpenMP_CXX
                      PRIVATE Ceres::ceres PkgConfig::IPOPT)
