# The quadruped floor's benchmark against the simulator (floor.cmake generates its terms).
if(TARGET quadruped_floor_terms)
  hybridgait_add_benchmark(quadruped_floor_bench
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/quadruped_floor_bench.cc
    LIBS hybridgait::sim hybridgait::cycles hybridgait::models SUNDIALS::cvodes
         SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint)
  hybridgait_use_floor(quadruped_floor_bench)
endif()
