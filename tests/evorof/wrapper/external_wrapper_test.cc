#include "evorof/wrapper/external_wrapper.h"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/common/forwarding_brain.h"
#include "tests/common/scratch_dir.h"

#include "evorof/common/error.h"
#include "evorof/common/interrupt.h"
#include "evorof/common/rng.h"

namespace evorof {
namespace {

// a controller whose output is a fixed affine function of its inputs
class Affine : public Evolvable {
 public:
  Affine(double w0, double w1, double b) : w0_(w0), w1_(w1), b_(b) {}
  std::string type() const override { return "affine"; }
  void Initialize(Rng&) override {}
  void Mutate(Rng&, bool) override {}
  std::unique_ptr<Evolvable> Crossover(const Evolvable&, Rng&) const override { return Clone(); }
  std::unique_ptr<Evolvable> Clone() const override { return std::make_unique<Affine>(*this); }
  std::unique_ptr<Brain> MakeBrain() const override {
    ++made;
    return std::make_unique<testing::ForwardingBrain<Affine>>(*this);
  }
  void OnReset() const {}
  void OnStep(double, std::span<const double> in, std::span<double> out) const {
    out[0] = w0_ * in[0] + w1_ * in[1] + b_;
  }
  std::string Serialize() const override { return ""; }
  std::size_t size() const override { return 3; }
  ControllerShape shape() const override { return {2, 1}; }
  mutable int made = 0;  ///< brains made: one per episode

 private:
  double w0_, w1_, b_;
};

// what env_target.py computes, for checking the protocol end to end
double Expected(const Affine& proto, std::uint64_t seed) {
  Affine c = proto;
  const double a = static_cast<double>(seed % 1000) / 1000.0;
  double total = 0.0, second = 1.0 - a;
  for (int step = 1; step <= 3; ++step) {
    const double in[2] = {a, second};
    double out[1];
    c.OnStep(0.0, in, out);
    const double target = 0.25 + 0.5 * a * step / 3.0;
    total -= (out[0] - target) * (out[0] - target);
    second = step / 3.0;
  }
  return total;
}

const char* kEnv = "/usr/bin/python3 tests/evorof/wrapper/env_target.py";

std::string ErrorOf(const std::string& command, double timeout_s = 5.0) {
  try {
    ExternalWrapper wrapper({command, 1, timeout_s});
    Affine c(1, 0, 0);
    wrapper.Evaluate({{{&c}, 11}, {{&c}, 12}});
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ExternalWrapperTest, RunsEpisodesOverTheProtocol) {
  ExternalWrapper wrapper({kEnv, 1, 5.0});
  EXPECT_EQ(wrapper.shape().inputs, 2);
  EXPECT_EQ(wrapper.shape().outputs, 1);
  EXPECT_EQ(wrapper.environment(), nullptr);
  Affine a(0.3, -0.2, 0.1), b(0.0, 0.5, 0.2);
  const auto records = wrapper.Evaluate({{{&a}, 1234}, {{&b}, 987654321}, {{&a}, 5}});
  ASSERT_EQ(records.size(), 3u);
  EXPECT_NEAR(records[0][0].reported, Expected(a, 1234), 1e-12);
  EXPECT_NEAR(records[1][0].reported, Expected(b, 987654321), 1e-12);
  EXPECT_NEAR(records[2][0].reported, Expected(a, 5), 1e-12);
  EXPECT_EQ(records[0][0].steps, 3);
  EXPECT_EQ(a.made, 2);  // a fresh brain for each of its episodes
  wrapper.Close();
}

TEST(ExternalWrapperTest, WorkersInParallelGiveTheSameRecords) {
  std::vector<Affine> controllers;
  Rng rng(3);
  for (int k = 0; k < 24; ++k)
    controllers.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
  auto run = [&](int workers) {
    ExternalWrapper wrapper({kEnv, workers, 5.0});
    std::vector<EvaluationJob> jobs;
    for (std::size_t k = 0; k < controllers.size(); ++k)
      jobs.push_back({{&controllers[k]}, DeriveSeed(7, {k})});
    std::vector<double> fitness;
    for (int batch = 0; batch < 2; ++batch)
      for (const EpisodeRecords& r : wrapper.Evaluate(jobs)) fitness.push_back(r[0].reported);
    return fitness;
  };
  const std::vector<double> one = run(1), four = run(4);
  EXPECT_EQ(one, four);
  for (std::size_t k = 0; k < controllers.size(); ++k)
    EXPECT_NEAR(one[k], Expected(controllers[k], DeriveSeed(7, {k})), 1e-12);
}

TEST(ExternalWrapperTest, ProtocolViolationsNameTheCommandAndTheLine) {
  struct Case {
    std::string command, expected;
  };
  const std::vector<Case> cases = {
      {"echo env 2 1; read a; echo obs 1", "expected 2 values after 'obs', got 1"},
      {"echo env 2 1; read a; echo obs 1 nan", "value 2 'nan' is not a finite number"},
      {"echo env 2 1; read a; echo hello world",
       "line 'hello world': expected 'obs ...' or 'done <fitness>'"},
      {"echo env 2 1; read a; echo done inf", "expected 'done <fitness>' with one finite number"},
      {"echo env 2 1; read a; exit 3", "the process ended early (exit status 3)"},
      {"echo hello", "line 'hello': expected 'env <n_inputs> <n_outputs>'"},
      {"echo env 2 0", "n_outputs '0' is not a count (0 <= n_inputs <= 50000, 1 <= n_outputs"},
      {"echo env 100000000 1", "n_inputs '100000000' is not a count"},
      {"echo env 1000 1000", "(n_inputs + 1) x n_outputs is more than 1000000"},
      {"printf 'obs \\377\\n'", "invalid UTF-8 at byte 5 of the line"},
      {"exit 0", "the process ended early (exit status 0)"},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf(c.command);
    EXPECT_NE(message.find("external command '" + c.command + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.command << " -> " << message;
  }
  // the offending line's number is given: line 2 is the first reply after env
  EXPECT_NE(ErrorOf("echo env 2 1; read a; echo obs 1 2; read a; echo obs x 2")
                .find("':3: worker 0: line 'obs x 2'"),
            std::string::npos)
      << ErrorOf("echo env 2 1; read a; echo obs 1 2; read a; echo obs x 2");
}

// a program whose output ends, or that ends while what it started holds its output, is named
// so at once, not after the timeout
TEST(ExternalWrapperTest, AClosedOutputOrAnEndedProgramIsToldAtOnce) {
  const struct {
    const char* command;
    const char* expected;
  } cases[] = {
      {"echo env 2 1; read a; exec >&-; sleep 20",
       "the process closed its output (stdout) and is still running"},
      {"exec >&-; sleep 20", "the process closed its output (stdout) and is still running"},
      {"echo env 2 1; read a; sleep 20 & exit 4", "the process ended early (exit status 4)"},
      {"sleep 20 & exit 5", "the process ended early (exit status 5)"},
  };
  for (const auto& c : cases) {
    const auto start = std::chrono::steady_clock::now();
    const std::string message = ErrorOf(c.command, 10.0);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.command << " -> " << message;
    EXPECT_LT(seconds, 5.0) << c.command;
  }
}

TEST(ExternalWrapperTest, NoReplyWithinTheTimeoutIsAnError) {
  const auto start = std::chrono::steady_clock::now();
  const std::string message = ErrorOf("echo env 2 1; read a; sleep 5", 0.3);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(message.find("no reply within 0.3"), std::string::npos) << message;
  EXPECT_LT(seconds, 3.0);
  EXPECT_NE(ErrorOf("sleep 5", 0.2).find("no 'env <n_inputs> <n_outputs>' line within"),
            std::string::npos);
}

TEST(ExternalWrapperTest, AFailureKeepsTheEpisodesThatFinished) {
  ExternalWrapper wrapper({std::string(kEnv) + " --die-after 3", 1, 5.0});
  Affine c(0.1, 0.1, 0.1);
  try {
    wrapper.Evaluate({{{&c}, 1}, {{&c}, 2}, {{&c}, 3}, {{&c}, 4}});
    FAIL() << "no error";
  } catch (const EvaluationError& e) {
    ASSERT_EQ(e.finished().size(), 4u);
    EXPECT_TRUE(e.finished()[0].has_value());
    EXPECT_TRUE(e.finished()[1].has_value());
    EXPECT_FALSE(e.finished()[2].has_value());
    EXPECT_NEAR((*e.finished()[1])[0].reported, Expected(c, 2), 1e-12);
    EXPECT_NE(std::string(e.what()).find("exit status 3"), std::string::npos) << e.what();
  }
}

TEST(ExternalWrapperTest, CloseEndsWhatTheCommandStarted) {
  const test_support::ScratchDir scratch("evorof_close_test");
  const std::string file = scratch / "pid";
  {
    // the shell starts a long sleep in the background and waits for it, ignoring quit
    ExternalWrapper wrapper({"echo env 1 1; sleep 30 & echo $! > " + file + "; wait", 1, 5.0});
    const auto start = std::chrono::steady_clock::now();
    wrapper.Close();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 3.0);
  }
  FILE* f = std::fopen(file.c_str(), "r");
  ASSERT_NE(f, nullptr);
  long pid = 0;
  ASSERT_EQ(std::fscanf(f, "%ld", &pid), 1);
  std::fclose(f);
  // the background sleep has ended (killed with its process group); a zombie waiting for
  // init to reap it counts as ended
  auto ended = [pid] {
    if (kill(static_cast<pid_t>(pid), 0) != 0) return true;
    FILE* stat = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
    if (!stat) return true;
    char buffer[256] = {0};
    const bool read = std::fgets(buffer, sizeof buffer, stat) != nullptr;
    std::fclose(stat);
    const char* close_paren = read ? std::strrchr(buffer, ')') : nullptr;
    return close_paren && close_paren[1] == ' ' && close_paren[2] == 'Z';
  };
  bool gone = false;
  for (int k = 0; k < 100 && !gone; ++k) {
    gone = ended();
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "process " << pid << " still runs";
}

// an environment that answers every act and never says done: the episode ends at its bound
// of steps or of wall time, an error naming the environment and the key
TEST(ExternalWrapperTest, AnEpisodeThatNeverEndsIsBounded) {
  const std::string endless = std::string(kEnv) + " --endless-after 2";
  ExternalSettings steps{endless, 1, 5.0};
  steps.max_episode_steps = 50;
  Affine c(0.1, 0.1, 0.1);
  try {
    ExternalWrapper wrapper(steps);
    wrapper.Evaluate({{{&c}, 1}, {{&c}, 2}});
    FAIL() << "no error";
  } catch (const EvaluationError& e) {
    EXPECT_NE(std::string(e.what()).find("external command '" + endless + "':"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find(
                  "the episode did not end within 50 steps (environment.max_episode_steps)"),
              std::string::npos)
        << e.what();
    EXPECT_TRUE(e.finished()[0].has_value());  // the first episode ended in 3 steps
  }
  ExternalSettings time{endless, 1, 5.0};
  time.max_episode_s = 0.3;
  const auto start = std::chrono::steady_clock::now();
  try {
    ExternalWrapper wrapper(time);
    wrapper.Evaluate({{{&c}, 1}, {{&c}, 2}});
    FAIL() << "no error";
  } catch (const EvaluationError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "the episode did not end within 0.3 s (environment.max_episode_s)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 3.0);
}

// SIGTERM during an episode that never ends: Evaluate gives up the batch within about a second
// (in a child process: the signal is remembered for the rest of the process)
TEST(ExternalWrapperTest, ASignalEndsAnEpisodeThatNeverEnds) {
  std::fflush(nullptr);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    CatchInterrupts("");
    ExternalWrapper wrapper({std::string(kEnv) + " --endless-after 1", 1, 5.0});
    std::thread signal([] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      kill(getpid(), SIGTERM);
    });
    Affine c(0.1, 0.1, 0.1);
    const auto start = std::chrono::steady_clock::now();
    int code = 10;
    try {
      wrapper.Evaluate({{{&c}, 1}});
    } catch (const EvaluationInterrupted&) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      code = seconds < 2.0 ? 0 : 11;
    } catch (...) {
      code = 12;
    }
    signal.join();
    _exit(code);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(ExternalWrapperTest, WorkersMustAgreeOnTheShape) {
  // the first worker to start makes the directory and says 2 inputs, the second says 3
  const test_support::ScratchDir scratch("evorof_shape_test");
  std::string error;
  const std::string dir = scratch / "shape";
  try {
    ExternalWrapper wrapper(
        {"if mkdir " + dir + " 2>/dev/null; then echo env 2 1; else echo env 3 1; fi; cat", 2,
         5.0});
  } catch (const Error& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("workers disagree on the shape"), std::string::npos) << error;
}

// the line parsers on their own, without a process
TEST(ExternalProtocolLines, EnvLine) {
  ControllerShape shape;
  EXPECT_EQ(ParseEnvLine("env 3\t2 ", shape), "");
  EXPECT_EQ(shape.inputs, 3);
  EXPECT_EQ(shape.outputs, 2);
  EXPECT_EQ(ParseEnvLine("env 0 1", shape), "");
  EXPECT_EQ(ParseEnvLine("env 1", shape), "expected 'env <n_inputs> <n_outputs>'");
  EXPECT_EQ(ParseEnvLine("obs 1 2", shape), "expected 'env <n_inputs> <n_outputs>'");
  EXPECT_NE(ParseEnvLine("env -1 2", shape).find("n_inputs '-1' is not a count"),
            std::string::npos);
  EXPECT_NE(ParseEnvLine("env 1 0", shape).find("n_outputs '0' is not a count"), std::string::npos);
  EXPECT_NE(ParseEnvLine("env 1 1000001", shape).find("n_outputs"), std::string::npos);
  EXPECT_NE(ParseEnvLine("env 99999999999999999999 1", shape).find("n_inputs"), std::string::npos);
}

TEST(ExternalProtocolLines, EpisodeLine) {
  std::vector<double> inputs(2);
  bool done = true;
  double fitness = 0.0;
  EXPECT_EQ(ParseEpisodeLine("obs 0.5 -1e3", inputs, done, fitness), "");
  EXPECT_FALSE(done);
  EXPECT_EQ(inputs, (std::vector<double>{0.5, -1e3}));
  EXPECT_EQ(ParseEpisodeLine("done 7.25", inputs, done, fitness), "");
  EXPECT_TRUE(done);
  EXPECT_EQ(fitness, 7.25);
  EXPECT_EQ(ParseEpisodeLine("   ", inputs, done, fitness),
            "empty line; expected 'obs ...' or 'done <fitness>'");
  EXPECT_EQ(ParseEpisodeLine("obs 1", inputs, done, fitness),
            "expected 2 values after 'obs', got 1");
  EXPECT_EQ(ParseEpisodeLine("obs 1 nan", inputs, done, fitness),
            "value 2 'nan' is not a finite number");
  EXPECT_EQ(ParseEpisodeLine("obs 1 1e999", inputs, done, fitness),
            "value 2 '1e999' is not a finite number");
  EXPECT_EQ(ParseEpisodeLine("done", inputs, done, fitness),
            "expected 'done <fitness>' with one finite number");
  EXPECT_EQ(ParseEpisodeLine("done 1 2", inputs, done, fitness),
            "expected 'done <fitness>' with one finite number");
  EXPECT_EQ(ParseEpisodeLine("act 1", inputs, done, fitness),
            "expected 'obs ...' or 'done <fitness>'");
  std::vector<double> none;
  EXPECT_EQ(ParseEpisodeLine("obs", none, done, fitness), "");
}

}  // namespace
}  // namespace evorof
