add_library(gouge_dem
  contact_law.cpp
  contact_forces.cpp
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
target_link_libraries(gouge_dem PUBLIC gouge_common PRIVATE OpenMP::OpenMP_CXX)
