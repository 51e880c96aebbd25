add_library(demcal_slope lem.cpp)
target_link_libraries(demcal_slope PUBLIC demcal_core PRIVATE NLopt::nlopt)
