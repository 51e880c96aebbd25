# The `demcal` command line: one file per subcommand (commands.h), over the libraries.
add_executable(demcal main.cpp run_command.cpp verify_command.cpp bench_command.cpp tilt_command.cpp tilt_studies.cpp
  apparatus_options.cpp calibrate_command.cpp lem_command.cpp slope_command.cpp shear_command.cpp material_command.cpp biaxial_command.cpp material_tables.cpp
  stability_command.cpp replicate_command.cpp export_command.cpp peers_command.cpp)
target_link_libraries(demcal PRIVATE demcal_core demcal_io demcal_interop demcal_verify demcal_jobs demcal_bench
  demcal_tiltbench demcal_calibration demcal_slope demcal_replication CLI11::CLI11 glog::glog)
if(DEMCAL_PCH)
  target_precompile_headers(demcal PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <fmt/format.h> <Eigen/Dense>)
endif()
