# optimiser: identification (Ceres), design optimisation (Ipopt) and parallel evaluation
# (OpenMP) behind the project's own problem and result types. See README.md in this folder.
find_package(Ceres 2.1 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Parallel evaluation, studies and Hopf sweeps need neither Ceres nor Ipopt: their own library,
# so that an MPI program can use them without Ipopt's MUMPS and its dummy MPI symbols.
set(WHEELSET_EVALUATION_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/src/parallel_for.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/batch_evaluation.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/design_study.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/latin_hypercube.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/hopf_study.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/hopf_report.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/case_comparison.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/case_comparison_report.cpp)
add_library(wheelset_evaluation ${WHEELSET_EVALUATION_SOURCES})
target_include_directories(wheelset_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Eigen must not start threads of its own: parallelism is ours, over independent slots.
target_compile_definitions(wheelset_evaluation PUBLIC EIGEN_DONT_PARALLELIZE)
target_link_libraries(wheelset_evaluation PUBLIC wheelset_solver OpenMP::OpenMP_CXX)

file(GLOB WHEELSET_OPTIMISER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM WHEELSET_OPTIMISER_SOURCES ${WHEELSET_EVALUATION_SOURCES})
add_library(wheelset_optimiser ${WHEELSET_OPTIMISER_SOURCES})
target_link_libraries(wheelset_optimiser PUBLIC wheelset_evaluation PRIVATE Ceres::ceres PkgConfig::IPOPT)
