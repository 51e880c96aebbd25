# The engine against closed forms (verification.h: `demcal verify`) and the integrator's
# stability map (stability_map.h).
add_library(demcal_verify verification.cpp stability_map.cpp)
add_library(demcal::verify ALIAS demcal_verify)
target_link_libraries(demcal_verify PUBLIC demcal_core PRIVATE demcal_io)
