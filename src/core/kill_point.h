#pragma once
/// \file Kill points for the tests of `--resume`: with the environment variable
/// `FUSELAB_KILL_AT=NAME[:N]`, the N-th time (default the first) this process passes kill_point("NAME")
/// it sends itself SIGKILL, as a preempted node or a power cut would end it: no handler runs, no file is
/// cleaned up. Without the variable a kill point does nothing (one relaxed load). The points are
/// named in docs/reliability.md ("Resume").
namespace fuselab {

void kill_point(const char* name);

}  // namespace fuselab
