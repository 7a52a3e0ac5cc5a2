// surge: the Surge command-line program. Subcommands:
//   demo    water-box run with a JSON report and a picture
//   run     a scene file (docs/scene-format.md): run it, print a JSON summary
//   resolve a scene file's resolved form (overrides, expressions and defaults as numbers)
//   bench   time the bundled scenes (Google-Benchmark-style JSON), or compare two results
//   sweep   run time against error on the dam break (CSV)
// Exit codes: 0 success, 2 bad arguments, 1 an error while running (message on stderr);
// 3: `bench --compare` found a benchmark slower than its threshold;
// 4: `run --mp4` without ffmpeg on PATH (refused before running; run_command.h).

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <vector>

#include "bench_command.h"
#include "command.h"
#include "demo_command.h"
#include "resolve_command.h"
#include "run_command.h"
#include "stress_command.h"
#include "surge/error.h"
#include "sweep_command.h"

int main(int argc, char** argv) {
  CLI::App app{"Surge: 2D particle engine"};
  app.require_subcommand(1);
  const std::vector<surge::cli::Command> commands = {
      surge::cli::addDemoCommand(app), surge::cli::addRunCommand(app), surge::cli::addResolveCommand(app),
      surge::cli::addBenchCommand(app), surge::cli::addSweepCommand(app), surge::cli::addStressCommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is a "parse error" with code 0.
  }
  try {
    for (const auto& command : commands)
      if (command.app->parsed()) return command.run();
  } catch (const surge::Error& e) {
    std::cerr << "surge: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "surge: " << e.what() << '\n';
    return 1;
  }
  return 2;
}
