// How a process knows that an MPI launcher started it, with or without MPI built in.
#include <cstdlib>

#include "candela/dist/team.h"

namespace candela::dist {

bool launched_by_mpi() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
        if (const char* v = std::getenv(name); v && *v) return true;
    return false;
}

}  // namespace candela::dist
