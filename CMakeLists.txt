cmake_minimum_required(VERSION 3.22)
project(sloshsph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SLOSHSPH_WERROR "Treat warnings in our code as errors" ON)

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
# Parallel HDF5 (Debian's libhdf5-openmpi-dev): the ranks of a run write one snapshot or
# checkpoint together with MPI-IO (io/file_group.hpp). One process uses it as the serial library.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "sloshsph needs the parallel (MPI) HDF5 library: apt install libhdf5-openmpi-dev "
                      "(bash tools/bootstrap.sh does). A build folder configured before it found the serial "
                      "one: delete its CMakeCache.txt, or configure a new folder.")
endif()
find_package(nlohmann_json 3.10 REQUIRED)
find_package(pugixml 1.11 REQUIRED)

# -fno-math-errno lets GCC vectorise sqrt; no -ffast-math and no FMA contraction: results must stay
# IEEE-reproducible, the same bits on every instruction set (scheme/pair_kernels.hpp).
set(SLOSHSPH_FLAGS -Wall -Wextra -Wpedantic -fno-math-errno -ffp-contract=off)
if(SLOSHSPH_WERROR)
  list(APPEND SLOSHSPH_FLAGS -Werror)
endif()
# `#pragma omp simd` asks for vectorisation; where clang cannot (the checking build at -O1 with
# sanitizers), the loop runs lane by lane with the same bits, so that is not an error.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  list(APPEND SLOSHSPH_FLAGS -Wno-pass-failed)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  list(APPEND SLOSHSPH_FLAGS -O3 -march=x86-64-v2)
endif()
# The checking build of CI (tools/check_build.sh): AddressSanitizer, UndefinedBehaviorSanitizer and
# libstdc++'s bounds assertions, on every target including the tests.
option(SLOSHSPH_SANITIZE "Build with ASan, UBSan and _GLIBCXX_ASSERTIONS" OFF)
if(SLOSHSPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_definitions(_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()

# One static library per layer, so that io and tank build (and their tests run) on their own.
function(sloshsph_library name)
  cmake_parse_arguments(ARG "" "" "DIRS;DEPS" ${ARGN})
  set(srcs "")
  foreach(d ${ARG_DIRS})
    file(GLOB s CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${d}/*.cpp)
    list(APPEND srcs ${s})
  endforeach()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${name} PRIVATE ${SLOSHSPH_FLAGS})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

# Open MPI (Debian's libopenmpi-dev): the processes of a run and their reductions (issue 53);
# Zoltan (libtrilinos-zoltan-dev): the recursive coordinate bisection of the particles.
find_package(MPI REQUIRED COMPONENTS C)
sloshsph_library(sloshsph_io DIRS io DEPS fmt::fmt tomlplusplus::tomlplusplus pugixml::pugixml ${HDF5_C_LIBRARIES} MPI::MPI_C)
target_include_directories(sloshsph_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(sloshsph_io PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX) # the C API only
sloshsph_library(sloshsph_tank DIRS tank DEPS Eigen3::Eigen fmt::fmt)
find_package(Zoltan CONFIG REQUIRED)
sloshsph_library(sloshsph_parallel DIRS parallel DEPS MPI::MPI_C ${Zoltan_LIBRARIES})
target_include_directories(sloshsph_parallel SYSTEM PRIVATE ${Zoltan_INCLUDE_DIRS})
target_compile_definitions(sloshsph_parallel PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX) # the C API only
sloshsph_library(sloshsph_core
  DIRS core kernel particles neighbours physics boundary scheme time diagnostics run
  DEPS sloshsph_io sloshsph_tank sloshsph_parallel Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_definitions(sloshsph_core PUBLIC EIGEN_DONT_PARALLELIZE)
# The vectorised kernels, one build per instruction set (scheme/isa.hpp chooses at run time).
# -fno-trapping-math lets the lanes' selects be computed without masked units (AVX2); it changes
# no result (InstructionSets.* compare the bits of every build).
set(SLOSHSPH_KERNELS ${PROJECT_SOURCE_DIR}/src/scheme/pair_kernels_x86_64)
set_source_files_properties(${SLOSHSPH_KERNELS}_v2.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
set_source_files_properties(${SLOSHSPH_KERNELS}_v3.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64-v3;-fno-trapping-math")
set_source_files_properties(${SLOSHSPH_KERNELS}_v4.cpp PROPERTIES
  COMPILE_OPTIONS "-march=x86-64-v4;-mprefer-vector-width=512;-fno-trapping-math")

add_executable(sloshsph src/app/main.cpp)
target_compile_options(sloshsph PRIVATE ${SLOSHSPH_FLAGS})
target_link_libraries(sloshsph PRIVATE sloshsph_core CLI11::CLI11)
# `sloshsph --version` names the commit: the header is rewritten at every build when it changes.
set(SLOSHSPH_VERSION_HEADER ${PROJECT_BINARY_DIR}/generated/version.hpp)
add_custom_target(sloshsph_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${SLOSHSPH_VERSION_HEADER} -DVERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${SLOSHSPH_VERSION_HEADER})
add_dependencies(sloshsph sloshsph_version)
target_include_directories(sloshsph PRIVATE ${PROJECT_BINARY_DIR}/generated)

enable_testing()
add_subdirectory(tests)
