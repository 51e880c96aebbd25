# The engine: bodies, walls, contact laws, friction rules, neighbour search, integration, the
# simulation and its time step and diagnostics. Nothing here reads or writes files: io/ does.
add_library(demcal_core
  bodies.cpp
  contact_law.cpp
  friction_rule.cpp
  material.cpp
  neighbor_list.cpp
  restitution.cpp
  simulation.cpp
  simulation_diagnostics.cpp
  simulation_forces.cpp
  simulation_integrate.cpp
  simulation_resort.cpp
  start_state.cpp
  timestep.cpp
  wall.cpp
)
add_library(demcal::core ALIAS demcal_core)
# One object per source whatever DEMCAL_UNITY says: the engine's code generation is what the
# benchmarks and callgrind counts measure, and its files are few (CMakeLists.txt).
set_target_properties(demcal_core PROPERTIES UNITY_BUILD OFF)
target_include_directories(demcal_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(demcal_core PUBLIC Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX)
