# The benchmark scenes A, B, C and the peer runs (LAMMPS, LIGGGHTS) that `demcal bench` and
# `demcal peers` use (scenes.h, peers.h), the tilt run as a LAMMPS deck (tilt_peer.h), and the Google Benchmark executable over them.
add_library(demcal_bench scenes.cpp peers.cpp tilt_peer.cpp)
add_library(demcal::bench ALIAS demcal_bench)
target_link_libraries(demcal_bench PUBLIC demcal_core demcal_interop demcal_tiltbench PRIVATE demcal_io)
if(DEMCAL_BUILD_BENCH)
  add_executable(demcal_benchmark demcal_benchmark.cpp)
  target_link_libraries(demcal_benchmark PRIVATE demcal_bench benchmark::benchmark)
endif()
