# REPORT.md of `demcal replicate`: the stages' outputs read back into one report with figures.
add_library(demcal_replication replication_report.cpp)
add_library(demcal::replication ALIAS demcal_replication)
target_include_directories(demcal_replication PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(demcal_replication PUBLIC nlohmann_json::nlohmann_json PRIVATE demcal_io)
