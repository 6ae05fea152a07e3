#include "experiments/wheeled/wheeled_task.h"

#include <algorithm>
#include <cmath>

#include "evorof/common/files.h"
#include "evorof/common/rng.h"
#include "evorof/genome/text_format.h"
#include "experiments/wheeled/wheeled_world.h"
#include "robot3d/sim/state.h"

namespace evorof::wheeled {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void PathMeter::Visit(const Eigen::Vector2d& position) {
  if (started_) distance_m_ += (position - last_).norm();
  started_ = true;
  last_ = position;
  cells_.insert({static_cast<long>(std::floor(position.x() / cell_m_)),
                 static_cast<long>(std::floor(position.y() / cell_m_))});
}

double PathMeter::exploration() const {
  return std::min(1.0, cells_visited() * cell_m_ / std::max(cell_m_, distance_m_));
}

std::string TrajectoryCsv(const Trace& trace, int robots) {
  std::string csv = "t";
  for (int r = 0; r < robots; ++r) {
    std::string prefix;
    if (robots > 1) prefix.append("r").append(std::to_string(r)).append(".");
    csv.append(",").append(prefix).append("com.x,").append(prefix).append("com.y");
  }
  csv += '\n';
  for (const std::vector<double>& row : trace) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k) csv += ',';
      csv += FormatExact(row[k]);
    }
    csv += '\n';
  }
  return csv;
}

std::vector<double> TraceRow(const WheeledWorld& world) {
  std::vector<double> row{world.state().time()};
  for (int r = 0; r < world.robots(); ++r) {
    const robot3d::GroundPose p = world.Pose(r);
    row.push_back(p.position.x());
    row.push_back(p.position.y());
  }
  return row;
}

ReplayRequest ReplaySettings::Request(std::int64_t seed) const {
  ReplayRequest request;
  request.seconds = replay_s;
  request.starts = replay_starts;
  request.seed = DeriveSeed(static_cast<std::uint64_t>(seed), "replay");
  return request;
}

nlohmann::json ReplayBest(const WheeledTask& task, std::span<Evolvable* const> best,
                          const std::string& run_directory, std::span<const char* const> keys,
                          nlohmann::json& out) {
  Trace trace;
  ReplayRequest request = task.DefaultReplay();
  request.first_trace = &trace;
  const nlohmann::json replay = task.Replay(best, request);
  for (const char* key : keys) out[key] = replay[key];
  out["replay"] = replay;
  if (!run_directory.empty()) {
    WriteFileAtomically(run_directory + "/best/trajectory.csv",
                        TrajectoryCsv(trace, task.task_world().robots()));
    WriteFileAtomically(run_directory + "/best/replay.json", replay.dump(2) + "\n");
  }
  return replay;
}

}  // namespace evorof::wheeled
