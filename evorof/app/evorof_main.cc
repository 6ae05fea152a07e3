// build/bin/evorof: the evolutionary framework's command line.

#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "evorof/common/error.h"
#include "evorof/common/version.h"

int main(int argc, char** argv) {
  CLI::App app{"evorof: evolve controllers (CGE genomes as rate or spiking networks)"};
  app.set_version_flag("--version", std::string("evorof ") + evorof::kVersion);
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? evorof::kExitOk : evorof::kExitBadInput;
  }
  try {
    if (app.get_subcommands().empty()) {
      std::fputs(app.help().c_str(), stdout);
    }
  } catch (const evorof::Error& e) {
    std::fprintf(stderr, "evorof: %s\n", e.what());
    return evorof::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evorof: internal error: %s\n", e.what());
    return evorof::kExitInternal;
  }
  return evorof::kExitOk;
}
