// vantage: command-line entry point. Subcommands are defined in cli/*_command.cpp.
#include <exception>
#include <iostream>
#include <new>

#include "commands.h"
#include "vantage/experiments/provenance.h"
#include "vantage/solvers/logging.h"

namespace vantage::cli {

void RegisterVersionCommand(CLI::App& app, ExitCode& exit_code) {
  CLI::App* cmd = app.add_subcommand("version", "Print version and build provenance");
  cmd->callback([&exit_code] {
    const Provenance p = CurrentProvenance();
    std::cout << "vantage " << p.version << " (git " << p.git_sha << ")\n";
    exit_code.value = 0;
  });
}

}  // namespace vantage::cli

// The registrations before the handler below only build CLI11's option tables.
int main(int argc, char** argv) {  // NOLINT(bugprone-exception-escape)
  vantage::InitLogging(argv[0]);
  CLI::App app{"vantage — active view planning of a gimbal camera for visual SLAM"};
  app.require_subcommand(1);
  vantage::cli::ExitCode exit_code;
  vantage::cli::RegisterVersionCommand(app, exit_code);
  vantage::cli::RegisterRunCommand(app, exit_code);
  vantage::cli::RegisterSweepCommand(app, exit_code);
  vantage::cli::RegisterTableCommand(app, exit_code);
  vantage::cli::RegisterMapStatsCommand(app, exit_code);
  vantage::cli::RegisterApeCommand(app, exit_code);
  vantage::cli::RegisterRpeCommand(app, exit_code);
  vantage::cli::RegisterPlanCommand(app, exit_code);
  vantage::cli::RegisterRegressionEvalCommand(app, exit_code);
  vantage::cli::RegisterMapEvalCommand(app, exit_code);
  vantage::cli::RegisterExportCommand(app, exit_code);
  vantage::cli::RegisterSlamCheckCommand(app, exit_code);
  vantage::cli::RegisterWorldStatsCommand(app, exit_code);
  vantage::cli::RegisterPlotCommand(app, exit_code);
  vantage::cli::RegisterOptionsCommand(app, exit_code);
  // The one top-level handler: nothing escapes uncaught (an uncaught exception aborts with
  // exit 134 and no message). Commands report expected errors themselves; this is the net.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::bad_alloc&) {
    std::cerr << "vantage: error: out of memory (the input or the requested sizes are too "
                 "large for this machine)\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "vantage: error: unexpected exception: " << e.what() << "\n";
    return 3;
  } catch (...) {
    std::cerr << "vantage: error: unexpected exception of unknown type\n";
    return 3;
  }
  // Results that cannot be written are lost results: a full disk or a closed pipe on stdout
  // is an error (e.g. `vantage ape ... > /dev/full`).
  std::cout.flush();
  if (!std::cout) {
    std::cerr << "vantage: error: cannot write the output to standard output\n";
    return exit_code.value != 0 ? exit_code.value : 1;
  }
  return exit_code.value;
}
