#pragma once
// Pipeline runs over the ranks of an MPI job: `mpirun -np N rockslide sweep|backanalyse|diagnose`
// (or Slurm's `srun`). Rank 0 runs the command itself (it loads and checks the configs, runs the
// sweep's bookkeeping, the back-analysis search or the diagnosis, and writes the tables), and
// hands each child pipeline run to a free slot on any rank, its own included. Every other rank
// only starts the child runs it is sent, on its own node, `--jobs` at a time, and tells rank 0
// how each ended. The scheduler is ProcessPool's runProcesses, as with `--jobs N` on one
// machine; only the slots differ. A child run's numbers depend on its config and thread count
// alone, so a batch gives the same numbers serially, with --jobs and under mpirun.
//
// The ranks share the output folder (NFS, Lustre, or one machine's disk): rank 0 reads each
// run's metrics from it, and runs that need the same stage key compute it once under the stage
// lock (pipeline/StageLock.hpp), whichever node they are on. The rockslide executable must be at
// the same path on every node, as mpirun requires anyway.
//
// Open MPI ends the whole job when a rank dies; the stages finished before are in the shared
// cache, so running the command again runs only what is missing.
#include <memory>

#include "ensemble/ProcessPool.hpp"

namespace rockslide::mpi {

// True when this process was started by an MPI launcher (Open MPI's mpirun, or a PMI/PMIx
// launcher such as srun): the environment names its rank.
bool launchedAsRank();

// MPI_Init on construction, MPI_Finalize on destruction. One per process, for the commands
// that fan out (sweep, backanalyse, diagnose) and only when launchedAsRank().
class Session {
  public:
    Session();
    // Rank 0 first tells every other rank to stop serving.
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    int rank() const { return m_rank; }
    int size() const { return m_size; }

    // Rank 0's slots: `jobs` (>= 1) children at once on every rank.
    std::shared_ptr<ProcessSlots> slots(int jobs);
    // A rank other than 0: starts the child runs rank 0 sends, `jobs` at a time, until rank 0
    // says stop. Returns the process's exit code (0).
    int serve(int jobs);

  private:
    int m_rank = 0, m_size = 1;
};

}  // namespace rockslide::mpi
