add_library(gouge_continuum
  column.cpp
  laws.cpp
  model_choice.cpp
  model_spec.cpp
  serial_vector.cpp
  band_solver.cpp
  bordered_tridiagonal.cpp
  newton.cpp
  steady_solver.cpp
  transient_solver.cpp
  vector_pow.cpp
)
target_link_libraries(gouge_continuum PUBLIC gouge_common Eigen3::Eigen
  PRIVATE SUNDIALS::kinsol_shared SUNDIALS::ida_shared SUNDIALS::nvecserial_shared
          SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared)
# glibc's vector math library for pow over a profile (continuum/vector_pow.hpp); without it,
# std::pow.
find_library(GOUGE_MVEC_LIBRARY mvec)
if(GOUGE_MVEC_LIBRARY AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_definitions(gouge_continuum PRIVATE GOUGE_LIBMVEC)
  target_link_libraries(gouge_continuum PRIVATE ${GOUGE_MVEC_LIBRARY})
endif()
# The vector operations are compiled twice (AVX2 and the baseline, picked at load time:
# continuum/serial_vector.cpp); without contraction into fused multiply-adds both give the
# same bits.
set_source_files_properties(serial_vector.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
