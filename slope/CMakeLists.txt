add_library(demcal_slope lem.cpp packing.cpp slope_model.cpp sliding_surface.cpp direct_shear.cpp biaxial.cpp material_calibration.cpp strength_correction.cpp material_file.cpp slope_study.cpp slope_report.cpp slope_markdown.cpp)
add_library(demcal::slope ALIAS demcal_slope)
target_link_libraries(demcal_slope PUBLIC demcal_core nlohmann_json::nlohmann_json PRIVATE demcal_io demcal_jobs NLopt::nlopt Ceres::ceres)
