find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(dem_tests
  dem/contact_kernel_test.cpp
  dem/contact_law_test.cpp
  dem/integrator_test.cpp
  dem/measurements_test.cpp
  dem/shear_run_test.cpp
  dem/size_distribution_test.cpp
  dem/preparation_version_test.cpp
  dem/steady_state_test.cpp
)
target_include_directories(dem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem_tests PRIVATE gouge_dem GTest::gtest_main)
gtest_discover_tests(dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)

add_executable(coupling_tests
  coupling/io/checkpoint_test.cpp
  coupling/analysis/ngf_fit_test.cpp
  coupling/io/engine_version_test.cpp
  coupling/cli/compare_test.cpp
  coupling/analysis/band_porosity_test.cpp
  coupling/io/fit_file_test.cpp
  coupling/analysis/fitting_test.cpp
  coupling/io/scene_file_test.cpp
  coupling/io/lammps_output_test.cpp
  coupling/runs/lammps_engine_test.cpp
  coupling/runs/run_verdict_test.cpp
  coupling/runs/model_evidence_test.cpp
)
target_include_directories(coupling_tests PRIVATE ${HDF5_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(coupling_tests PRIVATE GOUGE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(coupling_tests PRIVATE gouge_coupling ${HDF5_C_LIBRARIES} tomlplusplus::tomlplusplus GTest::gtest_main)
gtest_discover_tests(coupling_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)

add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh $<TARGET_FILE:gouge>)

add_executable(continuum_tests
  continuum/laws_test.cpp
  continuum/steady_solver_test.cpp
  continuum/jacobian_test.cpp
  continuum/transient_solver_test.cpp
  continuum/steady_reference_test.cpp
  continuum/transient_reference_test.cpp
  continuum/linear_algebra_test.cpp
  continuum/vector_pow_test.cpp
)
target_link_libraries(continuum_tests PRIVATE gouge_continuum SUNDIALS::nvecserial_shared
  SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared GTest::gtest_main)
gtest_discover_tests(continuum_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)
add_test(NAME cli_resume_extends COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.sh $<TARGET_FILE:gouge>)
add_test(NAME cli_stop_signal COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/stop_signal.sh $<TARGET_FILE:gouge>)
add_test(NAME cli_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/install.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
add_test(NAME cli_resume_threads COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume_threads.sh $<TARGET_FILE:gouge>)
add_test(NAME cli_threads_auto COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/threads_auto.sh $<TARGET_FILE:gouge>)
add_test(NAME cli_stability_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/stability_quick.sh $<TARGET_FILE:gouge>)
add_test(NAME cli_h5py_interop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/h5py_interop.sh $<TARGET_FILE:gouge>)
add_test(NAME cli_dilating_profile COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/dilating_profile.sh $<TARGET_FILE:gouge>)
add_test(NAME cli_sweep_and_plot COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep.sh $<TARGET_FILE:gouge>)
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME cli_sweep_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_mpi.sh $<TARGET_FILE:gouge>
                                      ${MPIEXEC_EXECUTABLE})
else()
  # MPI installed (scripts/setup.sh installs it) but not found by CMake: fail loudly instead of
  # letting the MPI sweep test vanish.
  find_program(GOUGE_MPIRUN NAMES mpirun mpiexec)
  if(GOUGE_MPIRUN)
    add_test(NAME cli_sweep_mpi COMMAND sh -c "echo '${GOUGE_MPIRUN} exists but CMake found no MPI for C: gouge sweep --mpi was not built'; exit 1")
  endif()
endif()

if(GOUGE_FUZZ)
  # Fuzz targets (tests/fuzz, seed corpora in tests/fuzz/corpus): scripts/sanitize.sh runs a
  # short smoke of each, scripts/fuzz.sh a long run.
  foreach(target scene fit_file checkpoint result)
    add_executable(fuzz_${target} fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE gouge_coupling)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# The Python module (docs/python.md), by Debian's pytest under /usr/bin/python3.
if(TARGET gouge_python)
  add_test(NAME python_module COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GOUGE_CLI=$<TARGET_FILE:gouge>;PYTHONDONTWRITEBYTECODE=1")
  # The notebook (examples/tour.ipynb), executed as a reader would run it, outputs discarded.
  add_test(NAME python_notebook COMMAND /usr/bin/python3 -m nbconvert --to notebook --execute
    --ExecutePreprocessor.timeout=300 --output-dir ${CMAKE_BINARY_DIR}/notebook ${CMAKE_SOURCE_DIR}/examples/tour.ipynb)
  set_tests_properties(python_notebook PROPERTIES TIMEOUT 400
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GOUGE_CLI=$<TARGET_FILE:gouge>;GOUGE_ROOT=${CMAKE_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
elseif(GOUGE_PYTHON)
  add_test(NAME python_module_not_built
    COMMAND sh -c "echo 'the Python module was not built: pybind11-dev missing (scripts/setup.sh installs it)'; exit 1")
endif()
add_test(NAME cli_disk_full COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/disk_full.sh $<TARGET_FILE:gouge>)
set_tests_properties(cli_disk_full PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cli_paraview_render
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/paraview_render.sh $<TARGET_FILE:gouge> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_paraview_render PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME cli_fit_ngf COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/fit_ngf.sh $<TARGET_FILE:gouge> ${CMAKE_SOURCE_DIR})
add_test(NAME cli_paths COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/paths.sh $<TARGET_FILE:gouge> ${CMAKE_SOURCE_DIR})
add_test(NAME cli_read_while_running COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/read_while_running.sh $<TARGET_FILE:gouge>)
add_test(NAME cli_lammps_engine COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/lammps_engine.sh $<TARGET_FILE:gouge>)
add_test(NAME source_rooms COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/rooms.sh ${CMAKE_SOURCE_DIR})

# Labels: `ctest -L unit` runs the unit tests alone (a couple of minutes), `-L cli` the
# command-line scripts, `-L python` the Python module's tests.
get_property(gouge_all_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS gouge_all_tests)
  if(t MATCHES "^cli_|^source_")
    set_tests_properties(${t} PROPERTIES LABELS cli)
  elseif(t MATCHES "^python_")
    set_tests_properties(${t} PROPERTIES LABELS python)
  endif()
endforeach()
