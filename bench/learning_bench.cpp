// Learner costs: one online update (the step loop's learn phase), and offline paper / lsq on a
// 600-record demonstration (60 s at 10 Hz).
#include <benchmark/benchmark.h>

#include "core/rng.h"
#include "learning/lsq_learner.h"
#include "learning/online_learner.h"
#include "learning/pair_learner.h"

namespace fuselab {
namespace {

std::vector<Record> demo_records(std::size_t n_behaviors, int n) {
  Rng rng(1);
  std::vector<Record> out;
  for (int i = 0; i < n; ++i) {
    Record r;
    r.t_s = 0.1 * i;
    Vec2 f;
    for (std::size_t k = 0; k < n_behaviors; ++k) {
      const Vec2 v = Vec2::polar(rng.uniform(-3.0, 3.0), rng.uniform(0.2, 2.0));
      r.vectors_R.push_back(v);
      f += v * (k == 0 ? 1.0 : 1.0 + static_cast<double>(k));
    }
    r.cmd_v_mps = 0.3;
    r.cmd_angle_rad = f.angle() + rng.normal(0.0, 0.03);
    out.push_back(r);
  }
  return out;
}

void BM_OnlineLearnerUpdate(benchmark::State& state) {
  const std::vector<Record> records = demo_records(2, 1024);
  OnlineLearner learner({"avoid", "wander"});
  std::size_t i = 0;
  for (auto _ : state) {
    learner.add(records[i++ & 1023]);
    benchmark::DoNotOptimize(learner.paper_estimate());
  }
}
BENCHMARK(BM_OnlineLearnerUpdate);

void BM_PaperLearner600(benchmark::State& state) {
  const std::vector<Record> records = demo_records(2, 600);
  for (auto _ : state) benchmark::DoNotOptimize(learn_paper({"avoid", "wander"}, records).weights[1]);
}
BENCHMARK(BM_PaperLearner600)->Unit(benchmark::kMillisecond);

void BM_LsqLearner600(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const std::vector<std::string> names = {"avoid", "wander", "attract", "sonar_avoid"};
  const std::vector<Record> records = demo_records(n, 600);
  for (auto _ : state)
    benchmark::DoNotOptimize(learn_lsq({names.begin(), names.begin() + static_cast<long>(n)}, records).weights[1]);
}
BENCHMARK(BM_LsqLearner600)->Arg(2)->Arg(3)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fuselab
