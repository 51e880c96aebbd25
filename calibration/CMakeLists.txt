add_library(demcal_calibration target_data.cpp tilt_model.cpp calibrate.cpp calibration_report.cpp response_surface.cpp)
add_library(demcal::calibration ALIAS demcal_calibration)
target_link_libraries(demcal_calibration PUBLIC demcal_tiltbench PRIVATE demcal_jobs demcal_io Ceres::ceres NLopt::nlopt)
