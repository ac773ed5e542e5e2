# dist/: a render spread over MPI ranks (docs/distributed.md). candela_dist holds the frame loop
# and the frame exchange over the render::Team interface and needs no MPI; candela_mpi is the
# Team over MPI_COMM_WORLD, for the executable only (so that Candela::candela_app's consumers
# need no MPI). Open MPI is optional: without it candela_mpi is the one-process stand-in, which
# refuses a launch by mpirun.
add_library(candela_dist STATIC frame.cpp frames.cpp launch.cpp)
add_library(Candela::candela_dist ALIAS candela_dist)
target_link_libraries(candela_dist PUBLIC candela)
target_compile_options(candela_dist PRIVATE -Wall -Wextra)

find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_library(candela_mpi STATIC team_mpi.cpp)
  target_link_libraries(candela_mpi PUBLIC candela_dist PRIVATE MPI::MPI_CXX)
  # The C API only: Open MPI's deprecated C++ bindings are not wanted.
  target_compile_definitions(candela_mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  target_compile_definitions(candela_mpi PUBLIC CANDELA_HAVE_MPI=1)
  set(CANDELA_HAVE_MPI ON CACHE INTERNAL "candela render runs across MPI ranks")
  message(STATUS "MPI found (${MPI_CXX_LIBRARIES}): candela render runs across MPI ranks")
else()
  add_library(candela_mpi STATIC team_none.cpp)
  target_link_libraries(candela_mpi PUBLIC candela_dist)
  set(CANDELA_HAVE_MPI OFF CACHE INTERNAL "candela render runs across MPI ranks")
  message(STATUS "MPI not found: candela render is one process (install the Debian packages "
                 "'libopenmpi-dev' and 'openmpi-bin', e.g. with scripts/setup.sh, to render "
                 "across MPI ranks)")
endif()
target_compile_options(candela_mpi PRIVATE -Wall -Wextra)
