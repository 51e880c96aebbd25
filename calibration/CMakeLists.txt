add_library(demcal_calibration target_data.cpp tilt_model.cpp calibrate.cpp calibration_report.cpp response_surface.cpp)
target_link_libraries(demcal_calibration PUBLIC demcal_tiltbench demcal_jobs PRIVATE Ceres::ceres NLopt::nlopt)
