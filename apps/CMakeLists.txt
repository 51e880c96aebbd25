add_library(demcal_bench_scenes ${PROJECT_SOURCE_DIR}/bench/scenes.cpp ${PROJECT_SOURCE_DIR}/bench/peers.cpp)
target_link_libraries(demcal_bench_scenes PUBLIC demcal_core)

add_executable(demcal main.cpp run_command.cpp verify_command.cpp bench_command.cpp tilt_command.cpp tilt_studies.cpp apparatus_options.cpp calibrate_command.cpp lem_command.cpp slope_command.cpp shear_command.cpp material_command.cpp stability_command.cpp replicate_command.cpp replication_report.cpp export_command.cpp peers_command.cpp)
target_link_libraries(demcal PRIVATE demcal_core demcal_jobs demcal_bench_scenes demcal_tiltbench demcal_calibration demcal_slope)
