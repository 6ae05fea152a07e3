#include "evorof/common/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace evorof {

std::string FormatDuration(double seconds) {
  const long long s = std::llround(std::max(0.0, seconds));
  char text[40];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%lldh%02lldm", s / 3600, s / 60 % 60);
  else if (s >= 60)
    std::snprintf(text, sizeof text, "%lldm%02llds", s / 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%llds", s);
  return text;
}

std::string Eta(double elapsed_s, double done, double left) {
  if (!(done > 0.0) || !(left > 0.0) || !std::isfinite(elapsed_s)) return "";
  return "ETA " + FormatDuration(elapsed_s / done * left);
}

}  // namespace evorof
