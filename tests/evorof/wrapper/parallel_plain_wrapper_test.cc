#include "evorof/wrapper/parallel_plain_wrapper.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "evorof/common/error.h"
#include "evorof/common/rng.h"
#include "tests/evorof/engine/test_evolvable.h"

namespace evorof {
namespace {

using testing::SphereEnvironment;
using testing::VectorEvolvable;

// restores a VectorEvolvable from "vector g1 g2 ..."
std::unique_ptr<Evolvable> LoadVector(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string tag;
  in >> tag;
  if (tag != "vector") throw Error(SourceLocation{source, 1, ""}, "not a vector");
  std::vector<double> genes;
  for (double g; in >> g;) genes.push_back(g);
  auto v = std::make_unique<VectorEvolvable>(std::move(genes));
  return v;
}

TEST(ParallelPlainWrapperTest, RecordsSurviveTheTextExactly) {
  EpisodeRecord r;
  r.steps = 123456;
  r.max_steps = 100000000;
  r.success = true;
  r.damping_sum = 0.1 + 0.2;
  r.reported = -std::numeric_limits<double>::denorm_min();
  r.errors = {1.0 / 3.0, 2.0 / 7.0, 0.0};
  const EpisodeRecord back =
      ParallelPlainWrapper::DecodeRecord(ParallelPlainWrapper::EncodeRecord(r));
  EXPECT_EQ(back.steps, r.steps);
  EXPECT_EQ(back.max_steps, r.max_steps);
  EXPECT_EQ(back.success, r.success);
  EXPECT_EQ(back.damping_sum, r.damping_sum);
  EXPECT_EQ(back.reported, r.reported);
  EXPECT_EQ(back.errors, r.errors);
  EXPECT_THROW(ParallelPlainWrapper::DecodeRecord("garbage"), Error);
}

TEST(ParallelPlainWrapperTest, WorkerProcessesGiveTheSerialRecords) {
  std::vector<VectorEvolvable> controllers;
  Rng rng(9);
  for (int k = 0; k < 17; ++k) {
    controllers.emplace_back(4);
    controllers.back().Initialize(rng);
  }
  std::vector<EvaluationJob> jobs;
  for (std::size_t k = 0; k < controllers.size(); ++k)
    jobs.push_back({&controllers[k], DeriveSeed(1, {k})});
  PlainWrapper serial(std::make_unique<SphereEnvironment>(4));
  const std::vector<EpisodeRecord> expected = serial.Evaluate(jobs);
  ParallelPlainWrapper parallel(std::make_unique<SphereEnvironment>(4), 3, LoadVector);
  EXPECT_EQ(parallel.shape().outputs, 4);
  for (int round = 0; round < 2; ++round) {
    const std::vector<EpisodeRecord> records = parallel.Evaluate(jobs);
    ASSERT_EQ(records.size(), expected.size());
    for (std::size_t k = 0; k < records.size(); ++k)
      EXPECT_EQ(records[k].reported, expected[k].reported) << k;
  }
  parallel.Close();
}

TEST(ParallelPlainWrapperTest, AGenomeTheWorkerCannotLoadIsAnError) {
  ParallelPlainWrapper parallel(
      std::make_unique<SphereEnvironment>(2), 2,
      [](const std::string&, const std::string& source) -> std::unique_ptr<Evolvable> {
        throw Error(SourceLocation{source, 1, ""}, "cannot read it");
      });
  VectorEvolvable c(2);
  try {
    parallel.Evaluate({{&c, 1}, {&c, 2}, {&c, 3}});
    FAIL() << "no error";
  } catch (const EvaluationError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read it"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evorof
