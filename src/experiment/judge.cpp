#include "experiment/judge.h"

namespace fuselab {

CorridorEnd run_corridor(Simulation& sim, const Region& exit, const std::optional<Region>& back_out,
                         const std::function<void(Simulation&)>& after_step) {
  while (sim.end_reason() == EndReason::kRunning) {
    sim.step();
    if (after_step) after_step(sim);
    const Vec2 p = sim.pose().position();
    if (exit.contains(p)) return CorridorEnd::kTraversed;
    if (back_out && back_out->contains(p)) return CorridorEnd::kBackedOut;
  }
  return CorridorEnd::kEnded;
}

namespace {

// Steps to the end of the run, as Simulation::run does, calling `after_step` after each step.
void run_to_end(Simulation& sim, const std::function<void(Simulation&)>& after_step) {
  if (!after_step) {
    sim.run();
    return;
  }
  while (sim.end_reason() == EndReason::kRunning) {
    sim.step();
    after_step(sim);
  }
}

ValidationOutcome judge_unchecked(Simulation& sim, const ValidationStart& start, const std::function<void(Simulation&)>& after_step) {
  switch (start.judge) {
    case Judge::kCorridor:
      // traversed: the robot reached the exit region; refused: it did not before the duration or a
      // stall ended the run, or it backed out first
      return run_corridor(sim, start.exit, start.back_out, after_step) == CorridorEnd::kTraversed ? OutcomeKind::kTraversed
                                                                                       : OutcomeKind::kRefused;
    case Judge::kGoal:
      sim.set_goal(start.goal);
      run_to_end(sim, after_step);
      return sim.outcome().reached_goal ? OutcomeKind::kReachedGoal : OutcomeKind::kStopped;
    case Judge::kVia:
      break;
  }
  // via: the run ends at the goal, at the duration or when stalled, as a goal run does
  sim.set_goal(start.goal);
  const ViaRegion* first = nullptr;
  auto look = [&] {
    if (first) return;
    const Vec2 p = sim.pose().position();
    for (const auto& r : start.via)
      if (r.box.contains(p)) {
        first = &r;
        return;
      }
  };
  look();
  while (sim.end_reason() == EndReason::kRunning) {
    sim.step();
    if (after_step) after_step(sim);
    look();
  }
  if (!sim.outcome().reached_goal) return OutcomeKind::kStopped;
  return first ? ValidationOutcome::via(first->name) : ValidationOutcome(OutcomeKind::kReachedGoal);
}

}  // namespace

ValidationOutcome judge_run(Simulation& sim, const ValidationStart& start, const std::function<void(Simulation&)>& after_step) {
  const ValidationOutcome o = judge_unchecked(sim, start, after_step);
  // leaving the world is an outcome no start expects
  return sim.end_reason() == EndReason::kLeftWorld ? ValidationOutcome(OutcomeKind::kLeftWorld) : o;
}

}  // namespace fuselab
