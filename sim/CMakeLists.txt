# libselp_sim: ODE + Eigen physics of the two domains (docs/simulation.md). Depends on
# core's domain types only; never on httplib.
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(selp_sim STATIC
  src/drone.cc
  src/kinematics.cc
  src/ode_world.cc
  src/pid_controller.cc
  src/runners.cc
  src/scenarios.cc
  src/simulate.cc
  src/svg.cc
  src/tabletop.cc
)
add_library(selp::sim ALIAS selp_sim)
target_include_directories(selp_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(selp_sim
  PUBLIC selp::domain nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::ODE Eigen3::Eigen Threads::Threads)
# Bit-for-bit reproducible runs: no FMA contraction and no fast-math,
# whatever the build type adds (x86-64 SSE2 has no excess precision).
target_compile_options(selp_sim PRIVATE -ffp-contract=off -fno-fast-math)
