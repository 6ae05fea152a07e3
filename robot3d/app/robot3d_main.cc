// build/bin/robot3d: the simulator's command line.

#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "evorof/common/version.h"
#include "robot3d/common/error.h"

int main(int argc, char** argv) {
  CLI::App app{"robot3d: simulate modular robot organisms described as URDF (ODE)"};
  app.set_version_flag("--version", std::string("robot3d ") + evorof::kVersion);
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
  } catch (const robot3d::Error& e) {
    std::fprintf(stderr, "robot3d: %s\n", e.what());
    return evorof::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robot3d: internal error: %s\n", e.what());
    return evorof::kExitInternal;
  }
  return evorof::kExitOk;
}
