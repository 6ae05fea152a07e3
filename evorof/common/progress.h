#pragma once
// Progress lines: durations and the estimated time left, written alike by
// `evorof run` (per generation) and `evorof sweep` (per finished run).

#include <string>

namespace evorof {

/// "45s", "3m05s", "2h07m": `seconds` rounded to whole seconds (negative: "0s").
std::string FormatDuration(double seconds);

/// "ETA 3m05s": the time left when `done` units of work took `elapsed_s` seconds and `left`
/// units remain, at the same rate; "" when nothing is done yet or nothing is left.
std::string Eta(double elapsed_s, double done, double left);

}  // namespace evorof
