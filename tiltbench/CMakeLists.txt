add_library(demcal_tiltbench sample.cpp tilt_scene.cpp tilt_run.cpp limit_equilibrium.cpp)
target_link_libraries(demcal_tiltbench PUBLIC demcal_core PRIVATE glpk)
