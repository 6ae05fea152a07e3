// libFuzzer target: a run directory's checkpoint.json read and checked against its run as
// `evorof run --resume DIR` does it (RunCommand: RunDirectory::ReadCheckpoint, then the
// engine's Restore of the islands, the counts, the files and the environment's part). The run
// is a small XOR run (kExperiment) made once in a scratch directory; before every input its
// files are put back and the input becomes its checkpoint.json. An input that fits resumes the
// run for the one generation left. Bad input is evorof::Error; anything else is a finding.
// The seed corpus (tests/fuzz/checkpoint/) holds checkpoints of this run.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "evorof/app/commands.h"
#include "evorof/common/error.h"

namespace {

namespace fs = std::filesystem;

constexpr const char* kExperiment = R"([environment]
type = "xor"

[run]
seed = 7
checkpoint_interval_s = 0
log_level = "off"

[stop]
max_generations = 3

[evolution]
islands = 2
population = 6
migration_interval = 1

[selection]
type = "generational"

[controller]
type = "ann"
)";

struct Scratch {
  fs::path root;  // the scratch directory
  fs::path run;   // where each input is resumed
  // the files of the run as it ended (its checkpoint of the last generation, no summary),
  // relative to its directory; put back from memory: a copy between files would be cut by
  // libFuzzer's timer signal (EINTR)
  std::vector<std::pair<fs::path, std::string>> files;
};

void Write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

const Scratch& MakeScratch() {
  static const Scratch scratch = [] {
    Scratch s;
    std::string pattern = (fs::temp_directory_path() / "fuzz_checkpoint.XXXXXX").string();
    if (!mkdtemp(pattern.data())) std::abort();
    s.root = pattern;
    // removed when the process ends (libFuzzer exits through exit() at -max_total_time)
    static const fs::path root = s.root;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(root, ec);
    });
    const fs::path finished = s.root / "finished";
    s.run = s.root / "run";
    Write(s.root / "xor.toml", kExperiment);
    // the summary line of every run to /dev/null: libFuzzer reports on stderr
    if (!freopen("/dev/null", "w", stdout)) std::abort();
    evorof::RunOptions options;
    options.experiment = (s.root / "xor.toml").string();
    options.out = finished.string();
    options.quiet = true;
    if (evorof::RunCommand(options) != evorof::kExitOk) std::abort();
    // resumable: the last generation not yet finished
    fs::remove(finished / "summary.json");
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(finished)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path(), std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      s.files.emplace_back(fs::relative(entry.path(), finished), text.str());
    }
    return s;
  }();
  return scratch;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Scratch& scratch = MakeScratch();
  std::error_code ec;
  fs::remove_all(scratch.run, ec);
  for (const auto& [name, text] : scratch.files) {
    fs::create_directories((scratch.run / name).parent_path(), ec);
    Write(scratch.run / name, text);
  }
  Write(scratch.run / "checkpoint.json", std::string(reinterpret_cast<const char*>(data), size));
  evorof::RunOptions options;
  options.resume = scratch.run.string();
  options.quiet = true;
  try {
    evorof::RunCommand(options);
  } catch (const evorof::Error&) {
  }
  return 0;
}
