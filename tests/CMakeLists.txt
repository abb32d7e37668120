find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(dem_tests
  dem/contact_law_test.cpp
  dem/integrator_test.cpp
  dem/measurements_test.cpp
  dem/shear_run_test.cpp
  dem/steady_state_test.cpp
)
target_link_libraries(dem_tests PRIVATE gouge_dem GTest::gtest_main)
gtest_discover_tests(dem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
