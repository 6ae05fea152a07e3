// DistributedWrapper in one process (no MPI job: one rank): the records it hands back, and
// the errors, are those of the wrapper it shares the episodes out from, in job order; which
// rank owns which island.
#include "evorof/engine/distributed_wrapper.h"

#include <memory>

#include <gtest/gtest.h>

#include "evorof/engine/distributed.h"

namespace evorof {
namespace {

// one record per agent from the seed: reported = seed + agent / 10, metrics too; the job
// of seed `fail_at` fails
class SeedWrapper : public Wrapper {
 public:
  explicit SeedWrapper(std::uint64_t fail_at) : fail_at_(fail_at) {}
  std::string description() const override { return "seeds"; }
  ControllerShape shape() const override { return {1, 1}; }
  int agents() const override { return 2; }
  std::vector<EpisodeRecords> Evaluate(const std::vector<EvaluationJob>& jobs) override {
    std::vector<EpisodeRecords> records;
    for (const EvaluationJob& job : jobs) {
      if (job.seed == fail_at_) {
        std::vector<std::optional<EpisodeRecords>> finished(records.begin(), records.end());
        finished.resize(jobs.size());
        throw EvaluationError(Error(SourceLocation{"env", 3, ""}, "episode failed"),
                              std::move(finished));
      }
      EpisodeRecords episode;
      for (int a = 0; a < 2; ++a) {
        EpisodeRecord r;
        r.steps = static_cast<long>(job.seed);
        r.reported = static_cast<double>(job.seed) + 0.1 * a + 1.0 / 3.0;
        r.took_part = a == 0 || job.seed % 2 == 0;
        r.metrics = {{"x", r.reported * 7.0}, {"y", -0.0}};
        episode.push_back(r);
      }
      records.push_back(episode);
    }
    return records;
  }

 private:
  std::uint64_t fail_at_;
};

std::vector<EvaluationJob> Jobs(int n) {
  std::vector<EvaluationJob> jobs;
  for (int k = 0; k < n; ++k) jobs.push_back({{nullptr, nullptr}, 100u + k, k % 3});
  return jobs;
}

void ExpectSame(const EpisodeRecords& a, const EpisodeRecords& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].steps, b[k].steps);
    EXPECT_EQ(a[k].reported, b[k].reported);  // bit for bit
    EXPECT_EQ(a[k].took_part, b[k].took_part);
    ASSERT_EQ(a[k].metrics.size(), b[k].metrics.size());
    for (std::size_t m = 0; m < a[k].metrics.size(); ++m) {
      EXPECT_EQ(a[k].metrics[m].name, b[k].metrics[m].name);
      EXPECT_EQ(a[k].metrics[m].value, b[k].metrics[m].value);
    }
  }
}

TEST(DistributedWrapperTest, RecordsAreThoseOfTheLocalWrapperInJobOrder) {
  ASSERT_EQ(distributed::Size(), 1);
  SeedWrapper local(0);
  const auto jobs = Jobs(7);
  const auto expected = local.Evaluate(jobs);
  for (auto mode : {DistributedWrapper::Mode::kIslands, DistributedWrapper::Mode::kEvaluations}) {
    DistributedWrapper wrapper(std::make_unique<SeedWrapper>(0), mode, 3);
    EXPECT_EQ(wrapper.agents(), 2);
    const auto records = wrapper.Evaluate(jobs);
    ASSERT_EQ(records.size(), expected.size());
    for (std::size_t j = 0; j < records.size(); ++j) ExpectSame(records[j], expected[j]);
    EXPECT_TRUE(wrapper.Evaluate({}).empty());
    EXPECT_GT(wrapper.bytes_sent(), 0);
  }
}

TEST(DistributedWrapperTest, AFailureKeepsTheEpisodesBeforeItAndItsMessage) {
  for (auto mode : {DistributedWrapper::Mode::kIslands, DistributedWrapper::Mode::kEvaluations}) {
    DistributedWrapper wrapper(std::make_unique<SeedWrapper>(103), mode, 3);
    try {
      wrapper.Evaluate(Jobs(6));
      FAIL() << "no error";
    } catch (const EvaluationError& e) {
      EXPECT_STREQ(e.what(), "env:3: episode failed");
      ASSERT_EQ(e.finished().size(), 6u);
      for (std::size_t j = 0; j < 3; ++j) {
        ASSERT_TRUE(e.finished()[j].has_value()) << j;
        EXPECT_EQ((*e.finished()[j])[0].steps, static_cast<long>(100 + j));
      }
      EXPECT_FALSE(e.finished()[3].has_value());
    }
    EXPECT_TRUE(distributed::ErrorsCollective());
  }
}

TEST(DistributedWrapperTest, EpisodesOfSeveralAgentsGoInBlocksSizedToTheRanksSpeeds) {
  // ten episodes of no one island between two of island 0 (which SharedOwners leaves out)
  std::vector<EvaluationJob> jobs;
  for (int k = 0; k < 12; ++k)
    jobs.push_back({{nullptr, nullptr}, 100u + k, k == 3 || k == 8 ? 0 : -1});
  auto blocks = [&](const std::vector<double>& speeds) {
    std::vector<int> shared;
    const std::vector<int> owners = DistributedWrapper::SharedOwners(jobs, speeds);
    EXPECT_EQ(owners[3], -1);
    EXPECT_EQ(owners[8], -1);
    for (std::size_t j = 0; j < jobs.size(); ++j)
      if (jobs[j].island < 0) shared.push_back(owners[j]);
    return shared;
  };
  // equal speeds (or one still unknown): equal blocks, in job order
  EXPECT_EQ(blocks({2.0, 2.0}), (std::vector<int>{0, 0, 0, 0, 0, 1, 1, 1, 1, 1}));
  EXPECT_EQ(blocks({0.0, 5.0}), (std::vector<int>{0, 0, 0, 0, 0, 1, 1, 1, 1, 1}));
  // rank 1 three times as fast: 10 / 4 = 2.5, rounded to 3, for rank 0
  EXPECT_EQ(blocks({1.0, 3.0}), (std::vector<int>{0, 0, 0, 1, 1, 1, 1, 1, 1, 1}));
  // three ranks, the middle one twice as fast: 2.5 -> 3, 7.5 -> 8
  EXPECT_EQ(blocks({1.0, 2.0, 1.0}), (std::vector<int>{0, 0, 0, 1, 1, 1, 1, 1, 2, 2}));
  // one rank: all of them
  EXPECT_EQ(blocks({7.0}), std::vector<int>(10, 0));
  EXPECT_THROW(DistributedWrapper::SharedOwners(jobs, {}), std::logic_error);
}

}  // namespace
}  // namespace evorof
