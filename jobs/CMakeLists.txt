# Independent jobs over OpenMP threads and MPI ranks (run_jobs.h), outside the engine.
add_library(demcal_jobs mpi.cpp)
add_library(demcal::jobs ALIAS demcal_jobs)
target_include_directories(demcal_jobs PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(demcal_jobs PUBLIC nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
# MPI (OpenMPI from Debian) distributes independent runs over ranks under mpirun; without it
# the same code runs them in one process.
if(MPI_CXX_FOUND OR MPI_C_FOUND)
  target_compile_definitions(demcal_jobs PRIVATE DEMCAL_HAVE_MPI)
  target_link_libraries(demcal_jobs PRIVATE MPI::MPI_C)
endif()
