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
using testing::LoadVector;
using testing::PairEnvironment;
using testing::VectorEvolvable;

// restores a VectorEvolvable from "vector g1 g2 ..."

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
    jobs.push_back({{&controllers[k]}, DeriveSeed(1, {k})});
  PlainWrapper serial(std::make_unique<SphereEnvironment>(4));
  const std::vector<EpisodeRecords> expected = serial.Evaluate(jobs);
  ParallelPlainWrapper parallel(std::make_unique<SphereEnvironment>(4), 3, LoadVector);
  EXPECT_EQ(parallel.shape().outputs, 4);
  for (int round = 0; round < 2; ++round) {
    const std::vector<EpisodeRecords> records = parallel.Evaluate(jobs);
    ASSERT_EQ(records.size(), expected.size());
    for (std::size_t k = 0; k < records.size(); ++k)
      EXPECT_EQ(records[k][0].reported, expected[k][0].reported) << k;
  }
  parallel.Close();
}

TEST(ParallelPlainWrapperTest, EpisodesOfSeveralAgentsGiveTheSerialRecords) {
  std::vector<VectorEvolvable> controllers;
  Rng rng(4);
  for (int k = 0; k < 12; ++k) {
    controllers.emplace_back(2);
    controllers.back().Initialize(rng);
  }
  std::vector<EvaluationJob> jobs;
  for (std::size_t k = 0; k + 1 < controllers.size(); k += 2)
    jobs.push_back({{&controllers[k], &controllers[k + 1]}, DeriveSeed(2, {k})});
  jobs.push_back({{&controllers[0], nullptr}, 77});  // the second agent takes no part
  PlainWrapper serial(std::make_unique<PairEnvironment>());
  const std::vector<EpisodeRecords> expected = serial.Evaluate(jobs);
  ParallelPlainWrapper parallel(std::make_unique<PairEnvironment>(), 2, LoadVector);
  EXPECT_EQ(parallel.agents(), 2);
  const std::vector<EpisodeRecords> records = parallel.Evaluate(jobs);
  ASSERT_EQ(records.size(), expected.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    ASSERT_EQ(records[k].size(), 2u);
    for (std::size_t a = 0; a < 2; ++a) {
      EXPECT_EQ(records[k][a].reported, expected[k][a].reported) << k;
      EXPECT_EQ(records[k][a].took_part, expected[k][a].took_part) << k;
      EXPECT_EQ(records[k][a].metrics, expected[k][a].metrics) << k;
    }
  }
  EXPECT_FALSE(records.back()[1].took_part);
  EXPECT_EQ(records[0][0].metrics.size(), 2u);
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
    parallel.Evaluate({{{&c}, 1}, {{&c}, 2}, {{&c}, 3}});
    FAIL() << "no error";
  } catch (const EvaluationError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read it"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evorof
