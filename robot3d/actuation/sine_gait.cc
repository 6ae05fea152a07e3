#include "robot3d/actuation/sine_gait.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

#include "evorof/common/files.h"
#include "robot3d/actuation/servo.h"
#include "robot3d/common/error.h"
#include "robot3d/model/model.h"

namespace robot3d {

namespace {

constexpr const char* kHeader = "joint,amplitude_rad,frequency_hz,phase_rad,offset_rad";
// the ranges of a row's numbers: amplitude and frequency non-negative, all within this
constexpr double kLimit = 1e3;

std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

}  // namespace

double JointSine::Target(double t) const {
  return amplitude_rad * std::sin(2.0 * std::numbers::pi * frequency_hz * t + phase_rad) +
         offset_rad;
}

SineGait SineGait::Travelling(const Model& model, double amplitude_rad, double frequency_hz,
                              double lag_rad) {
  SineGait gait;
  gait.joints.resize(model.joints.size());
  int k = 0;
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    if (!model.joints[j].actuated()) continue;
    gait.joints[j] = JointSine{amplitude_rad, frequency_hz, -k * lag_rad, 0.0};
    ++k;
  }
  return gait;
}

void ParseSineFile(const std::string& text, const std::string& file, const Model& model,
                   SineGait& gait) {
  gait.joints.resize(model.joints.size());
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool header = false;
  std::vector<bool> seen(model.joints.size(), false);
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    line = Trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    if (!header) {
      std::string compact;
      for (char c : line)
        if (c != ' ' && c != '\t') compact.push_back(c);
      if (compact != kHeader)
        throw Error(SourceLocation{file, number, "header"},
                    std::string("expected the header line '") + kHeader + "'");
      header = true;
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(Trim(cell));
    if (line.back() == ',') cells.push_back("");
    if (cells.size() != 5)
      throw Error(SourceLocation{file, number, "row"},
                  "expected 5 columns (" + std::string(kHeader) + "), got " +
                      std::to_string(cells.size()));
    const int j = model.FindJoint(cells[0]);
    if (j < 0)
      throw Error(SourceLocation{file, number, "joint"},
                  "no moving joint '" + cells[0] + "' in " + model.file);
    if (seen[static_cast<std::size_t>(j)])
      throw Error(SourceLocation{file, number, "joint"}, "joint '" + cells[0] + "' given twice");
    seen[static_cast<std::size_t>(j)] = true;
    static const char* kColumns[] = {"amplitude_rad", "frequency_hz", "phase_rad", "offset_rad"};
    double v[4];
    for (int c = 0; c < 4; ++c) {
      const std::string& s = cells[static_cast<std::size_t>(c + 1)];
      const char* end = s.data() + s.size();
      const auto [ptr, ec] = std::from_chars(s.data(), end, v[c]);
      const bool non_negative = c < 2;
      if (s.empty() || ec != std::errc() || ptr != end || !std::isfinite(v[c]) ||
          std::abs(v[c]) > kLimit || (non_negative && v[c] < 0))
        throw Error(SourceLocation{file, number, kColumns[c]},
                    "expected a finite number in [" + std::string(non_negative ? "0" : "-1000") +
                        ", 1000], got '" + s + "'");
    }
    gait.joints[static_cast<std::size_t>(j)] = JointSine{v[0], v[1], v[2], v[3]};
  }
  if (!header)
    throw Error(SourceLocation{file, number, "header"},
                std::string("empty: expected the header line '") + kHeader + "'");
}

void ReadSineFile(const std::string& path, const Model& model, SineGait& gait) {
  std::string text;
  try {
    text = evorof::ReadFile(path);
  } catch (const evorof::Error& e) {
    throw Error(e.what());
  }
  ParseSineFile(text, path, model, gait);
}

}  // namespace robot3d
