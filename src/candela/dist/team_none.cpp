// Built without MPI: every launch is one process. Under an MPI launcher that would be N copies
// of the same render, each writing the same file, so it is refused instead.
#include "candela/core/error.h"
#include "candela/dist/team.h"

namespace candela::dist {

std::unique_ptr<ProcessTeam> join(int*, char***) {
    if (launched_by_mpi())
        throw Error("started by an MPI launcher (mpirun, srun), but this candela was built "
                    "without MPI: install Open MPI (Debian: libopenmpi-dev openmpi-bin, "
                    "scripts/setup.sh) and rebuild");
    return nullptr;
}

}  // namespace candela::dist
