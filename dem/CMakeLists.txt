add_library(gouge_dem
  contact_kernel.cpp
  contact_law.cpp
  contact_forces.cpp
  grain_motion.cpp
  integrator.cpp
  measurements.cpp
  neighbour_list.cpp
  preparation.cpp
  run_summary.cpp
  scene.cpp
  shear_run.cpp
  size_distribution.cpp
  spatial_sort.cpp
  steady_state.cpp
  time_series.cpp
  walls.cpp
)
# No fused multiply-add anywhere in the engine: the kernels (contact_kernel.hpp) and builds for
# other CPUs then round identically.
target_compile_options(gouge_dem PRIVATE -ffp-contract=off)
target_link_libraries(gouge_dem PUBLIC gouge_common PRIVATE OpenMP::OpenMP_CXX)
