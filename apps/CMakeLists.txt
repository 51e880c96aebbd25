add_executable(vt_tmp /tmp/vt/main.cpp)
target_link_libraries(vt_tmp demcal_core)
