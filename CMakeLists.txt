cmake_minimum_required(VERSION 3.18)
project(meshseq VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

option(MESHSEQ_BUILD_TESTS "Build the C++ unit tests (Catch2)" OFF)

find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The segmentation core: readable without the bindings (cpp/meshseq/<stage>/).
add_library(meshseq_core STATIC
  cpp/meshseq/mesh.cpp
  cpp/meshseq/io/frame_cache.cpp
  cpp/meshseq/io/mesh_io.cpp
  cpp/meshseq/io/sequence_input.cpp
  cpp/meshseq/output/output_dir.cpp
  cpp/meshseq/output/palette.cpp
  cpp/meshseq/report/json_report.cpp
  cpp/meshseq/matching/surface_patches.cpp
  cpp/meshseq/matching/projection.cpp
  cpp/meshseq/matching/decimate.cpp
  cpp/meshseq/remapping/remap.cpp
  cpp/meshseq/io/npy.cpp
  cpp/meshseq/fit/horn.cpp
  cpp/meshseq/fit/stretch_fit.cpp
  cpp/meshseq/fit/surface_fit.cpp
  cpp/meshseq/fit/residuals.cpp
  cpp/meshseq/segmentation/adjacency.cpp
  cpp/meshseq/segmentation/region_growing.cpp
  cpp/meshseq/segmentation/cluster_merging.cpp
  cpp/meshseq/segmentation/decompose.cpp
  cpp/meshseq/segmentation/boundary_relaxation.cpp
  cpp/meshseq/segmentation/sequence_kinds.cpp
  cpp/meshseq/segmentation/cluster_poses.cpp
  cpp/meshseq/segmentation/cluster_sample.cpp
  cpp/meshseq/segmentation/surface_kinds.cpp
  cpp/meshseq/segmentation/surface_stretch_merge.cpp
  cpp/meshseq/segmentation/surface_misfit.cpp
  cpp/meshseq/segmentation/surface_relaxation.cpp
  cpp/meshseq/segmentation/sequence_static.cpp
  cpp/meshseq/segmentation/sequence_merge.cpp
  cpp/meshseq/segmentation/sequence_dates.cpp
  cpp/meshseq/segmentation/sequence_stretch_merge.cpp
  cpp/meshseq/segmentation/sequence_relaxation.cpp
  cpp/meshseq/segmentation/part_split.cpp
  cpp/meshseq/segmentation/whole_sequence.cpp
  cpp/meshseq/segmentation/segmenter.cpp
  cpp/meshseq/segmentation/stride.cpp
  cpp/meshseq/segmentation/thresholds.cpp
)
target_include_directories(meshseq_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
target_link_libraries(meshseq_core PUBLIC CGAL::CGAL Eigen3::Eigen)
set_target_properties(meshseq_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(meshseq_core PRIVATE -Wall -Wextra)
# Every source includes mesh.h, and with it CGAL's Surface_mesh and Eigen: parsed once, not in
# each of them (a clean build with the C++ tests on two cores: 3 min 47 s -> 2 min 17 s).
set(MESHSEQ_HEAVY_HEADERS <CGAL/Simple_cartesian.h> <CGAL/Surface_mesh.h> <Eigen/Dense>)
target_precompile_headers(meshseq_core PRIVATE ${MESHSEQ_HEAVY_HEADERS})

# The C++ executable: segments from mesh files (or a saved matching) without Python.
add_executable(meshseq-segment cpp/tools/meshseq_segment.cpp)
target_link_libraries(meshseq-segment PRIVATE meshseq_core)

if(SKBUILD)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core MODULE cpp/bindings/module.cpp)
  target_link_libraries(_core PRIVATE meshseq_core)
  install(TARGETS _core DESTINATION meshseq)
  install(TARGETS meshseq-segment DESTINATION ${SKBUILD_SCRIPTS_DIR})
endif()

if(MESHSEQ_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  enable_testing()
  include(Catch)
  file(GLOB MESHSEQ_CPP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/test_*.cpp)
  add_executable(meshseq_cpp_tests tests/cpp/main.cpp ${MESHSEQ_CPP_TESTS})
  target_link_libraries(meshseq_cpp_tests PRIVATE meshseq_core Catch2::Catch2)
  # main.cpp defines Catch's main before it includes catch.hpp: it keeps to itself.
  target_precompile_headers(meshseq_cpp_tests PRIVATE ${MESHSEQ_HEAVY_HEADERS} <catch2/catch.hpp>)
  set_source_files_properties(tests/cpp/main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
  catch_discover_tests(meshseq_cpp_tests)
  # The worker threads follow the CPU affinity (taskset, a container's cpuset), not the machine.
  find_program(MESHSEQ_TASKSET taskset)
  if(MESHSEQ_TASKSET)
    add_test(NAME usable_cores_follow_the_affinity
             COMMAND ${MESHSEQ_TASKSET} -c 0 $<TARGET_FILE:meshseq_cpp_tests> "[.affinity]")
  endif()
  add_test(NAME meshseq_segment_cli
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:meshseq-segment> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_test
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/cpp/cli_test.cmake)
endif()
