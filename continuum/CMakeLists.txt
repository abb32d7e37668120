add_library(gouge_continuum
  column.cpp
  model_choice.cpp
  model_spec.cpp
  serial_vector.cpp
  band_solver.cpp
  bordered_tridiagonal.cpp
  newton.cpp
  steady_solver.cpp
  transient_solver.cpp
)
target_link_libraries(gouge_continuum PUBLIC gouge_common Eigen3::Eigen
  PRIVATE SUNDIALS::kinsol_shared SUNDIALS::ida_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared)
