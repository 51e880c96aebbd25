add_library(demcal_tiltbench sample.cpp apparatus.cpp cell_stats.cpp tilt_scene.cpp tilt_run.cpp two_body_dem.cpp limit_equilibrium.cpp tilt_table.cpp tilt_report.cpp)
add_library(demcal::tiltbench ALIAS demcal_tiltbench)
target_link_libraries(demcal_tiltbench PUBLIC demcal_core nlohmann_json::nlohmann_json PRIVATE demcal_jobs demcal_io glpk)
