add_library(gouge_coupling
  bench_dem.cpp
  bench_continuum.cpp
  band_porosity.cpp
  checkpoint.cpp
  commands.cpp
  compare_command.cpp
  continuum_run.cpp
  continuum_sweep.cpp
  dem_command.cpp
  dem_result.cpp
  fit_command.cpp
  fitting.cpp
  result_layout.cpp
  result_reader.cpp
  hdf5_io.cpp
  localization.cpp
  progress.cpp
  scene_file.cpp
  sweep_command.cpp
  sweep_plan.cpp
  trajectory_writer.cpp
  version.cpp
)
target_compile_definitions(gouge_coupling PRIVATE GOUGE_VERSION="${PROJECT_VERSION}" GOUGE_GIT_HASH="${GOUGE_GIT_HASH}"
  GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(gouge_coupling PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(gouge_coupling
  PUBLIC gouge_dem gouge_continuum
  PRIVATE ${HDF5_C_LIBRARIES} tomlplusplus::tomlplusplus CLI11::CLI11 GSL::gsl)

if(MPI_C_FOUND)
  target_sources(gouge_coupling PRIVATE sweep_mpi.cpp)
  # The C API from C++: keep mpi.h from pulling in the deprecated C++ bindings.
  set_source_files_properties(sweep_mpi.cpp PROPERTIES COMPILE_DEFINITIONS "OMPI_SKIP_MPICXX;MPICH_SKIP_MPICXX")
  target_link_libraries(gouge_coupling PRIVATE MPI::MPI_C)
else()
  target_sources(gouge_coupling PRIVATE sweep_mpi_unavailable.cpp)
endif()

add_executable(gouge main.cpp)
target_link_libraries(gouge PRIVATE gouge_coupling CLI11::CLI11)

if(pybind11_FOUND)
  pybind11_add_module(gouge_python NO_EXTRAS python/module.cpp)
  set_target_properties(gouge_python PROPERTIES OUTPUT_NAME gouge LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(gouge_python PRIVATE gouge_coupling tomlplusplus::tomlplusplus)
endif()
