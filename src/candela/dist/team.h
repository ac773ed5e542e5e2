// A render::Team (render/team.h) for `candela render` under a launcher: the ranks of an MPI job
// (mpirun, srun), with the time each rank spends in MPI calls. Open MPI is an optional
// dependency: without it (no CANDELA_HAVE_MPI) join() always answers null and a render is one
// process, as before.
#pragma once

#include <memory>

#include "candela/render/team.h"

namespace candela::dist {

class ProcessTeam : public render::Team {
public:
    // Seconds spent inside MPI calls since the team was joined: waits for other ranks included.
    virtual double mpi_seconds() const = 0;
    // Ends every rank of the job with `code` (MPI_Abort): for an error on one rank, which the
    // others, waiting in a collective call, would never learn of.
    [[noreturn]] virtual void abort(int code) = 0;
};

// Whether this process was started by an MPI launcher: OMPI_COMM_WORLD_SIZE (Open MPI's
// mpirun), PMIX_RANK (srun --mpi=pmix, PRRTE) or PMI_SIZE (srun --mpi=pmi2, MPICH's Hydra).
bool launched_by_mpi();

// MPI_Init and the world communicator when launched_by_mpi() and Candela was built with MPI;
// null otherwise (a plain launch never initialises MPI, so it starts and behaves as before).
// The team's destructor calls MPI_Finalize. Throws candela::Error when launched by MPI but
// built without it, since every rank would then render the whole image on its own.
std::unique_ptr<ProcessTeam> join(int* argc, char*** argv);

}  // namespace candela::dist
