# Rooms (ARCHITECTURE.md): io (file formats), analysis (computations on results), runs (engines
# to results), cli (commands), bench; analysis and io include nothing above them.
add_library(gouge_coupling
  io/atomic_file.cpp
  io/checkpoint.cpp
  io/data_files.cpp
  io/hdf5_io.cpp
  io/lammps_deck.cpp
  io/lammps_output.cpp
  io/result_layout.cpp
  io/result_reader.cpp
  io/scene_file.cpp
  io/trajectory_writer.cpp
  io/version.cpp
  analysis/band_porosity.cpp
  analysis/fitting.cpp
  analysis/ngf_fit.cpp
  analysis/localization.cpp
  runs/continuum_run.cpp
  runs/model_evidence.cpp
  runs/continuum_sweep.cpp
  runs/dem_result.cpp
  runs/lammps_run.cpp
  runs/run_verdict.cpp
  cli/commands.cpp
  cli/compare_command.cpp
  cli/dem_command.cpp
  cli/fit_command.cpp
  cli/fit_ngf_command.cpp
  cli/judge_command.cpp
  cli/plot_command.cpp
  cli/progress.cpp
  cli/solve_command.cpp
  cli/stop_signals.cpp
  cli/sweep_command.cpp
  cli/sweep_plan.cpp
  bench/bench_fit.cpp
  bench/bench_continuum.cpp
  bench/bench_dem.cpp
  bench/plain_loop.cpp
)
target_compile_definitions(gouge_coupling PRIVATE GOUGE_VERSION="${PROJECT_VERSION}" GOUGE_GIT_HASH="${GOUGE_GIT_HASH}"
  GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(gouge_coupling PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(gouge_coupling
  PUBLIC gouge_dem gouge_continuum
  PRIVATE ${HDF5_C_LIBRARIES} tomlplusplus::tomlplusplus CLI11::CLI11 GSL::gsl)

if(MPI_C_FOUND)
  target_sources(gouge_coupling PRIVATE cli/sweep_mpi.cpp)
  # The C API from C++: keep mpi.h from pulling in the deprecated C++ bindings.
  set_source_files_properties(cli/sweep_mpi.cpp PROPERTIES COMPILE_DEFINITIONS "OMPI_SKIP_MPICXX;MPICH_SKIP_MPICXX")
  target_link_libraries(gouge_coupling PRIVATE MPI::MPI_C)
else()
  target_sources(gouge_coupling PRIVATE cli/sweep_mpi_unavailable.cpp)
endif()

add_executable(gouge cli/main.cpp)
target_link_libraries(gouge PRIVATE gouge_coupling CLI11::CLI11)

if(pybind11_FOUND)
  pybind11_add_module(gouge_python NO_EXTRAS python/module.cpp)
  set_target_properties(gouge_python PROPERTIES OUTPUT_NAME gouge LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(gouge_python PRIVATE gouge_coupling tomlplusplus::tomlplusplus)
endif()

# `cmake --install build [--prefix P]`: the binary, the scripts it runs (found beside it in
# P/share/gouge, coupling/io/data_files.hpp) and the Python module where Debian's
# /usr/bin/python3 looks for P = /usr/local (P/lib/python3.X/dist-packages).
install(TARGETS gouge RUNTIME DESTINATION bin)
install(FILES plot/gouge_plot.py ${CMAKE_SOURCE_DIR}/bench/continuum_scipy.py ${CMAKE_SOURCE_DIR}/data/model_accuracy.toml
              ${CMAKE_SOURCE_DIR}/data/calibration/ngf_fit.toml DESTINATION share/gouge)
if(pybind11_FOUND)
  set(GOUGE_PYTHON_INSTALL_DIR "lib/python3.${Python_VERSION_MINOR}/dist-packages"
      CACHE STRING "where `cmake --install` puts the Python module, relative to the prefix")
  install(TARGETS gouge_python LIBRARY DESTINATION ${GOUGE_PYTHON_INSTALL_DIR})
endif()
