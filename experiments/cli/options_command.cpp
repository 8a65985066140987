// vantage options: every declared option (vantage/experiments/option_catalog.h).
//
//   vantage options              key, default and doc, one per line
//   vantage options --markdown   the reference tables of docs/configs.md (between its markers)
//   vantage options --world      the world file's keys (configs/worlds/*.yaml), per block
//   vantage options --markdown --world
//                                the world reference of docs/simulation.md (between its markers)
#include <iostream>

#include "commands.h"
#include "vantage/experiments/experiment.h"
#include "vantage/experiments/option_catalog.h"
#include "vantage/experiments/sim/world_config.h"

namespace vantage::cli {

void RegisterOptionsCommand(CLI::App& app, ExitCode& exit_code) {
  auto markdown = std::make_shared<bool>(false);
  auto world = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "options", "List every declared option: key, type, default, range, unit and doc");
  cmd->add_flag("--markdown", *markdown, "The generated reference section of docs/configs.md");
  cmd->add_flag("--world", *world,
                "The world file's keys (configs/worlds/*.yaml) instead of the experiment config's; "
                "with --markdown the generated reference section of docs/simulation.md");
  cmd->callback([markdown, world, &exit_code] {
    if (*world) {
      if (*markdown) {
        std::cout << WorldFileReference();
      } else {
        for (const sim::WorldOptionSection& s : sim::WorldFileOptionInfo()) {
          std::cout << s.path << ":\n";
          for (const sim::WorldFileKey& k : s.keys) {
            std::cout << "  " << k.info.key << " = "
                      << (k.default_note.empty() ? k.info.default_text : "(" + k.default_note + ")")
                      << (k.info.unit.empty() ? "" : " [" + k.info.unit + "]") << "  # "
                      << k.info.doc << "\n";
          }
        }
      }
      exit_code.value = std::cout ? 0 : 1;
      return;
    }
    StatusOr<Config> defaults = LoadExperimentConfig("", {});
    if (!defaults.ok()) {
      std::cerr << "vantage options: " << defaults.status().ToString() << "\n";
      exit_code.value = 1;
      return;
    }
    if (*markdown) {
      std::cout << OptionsReference(*defaults);
    } else {
      for (const OptionInfo& o : DeclaredOptions()) {
        const Config::Entry* yaml = defaults->Find(o.key);
        std::cout << o.key << " = " << (yaml != nullptr ? yaml->text : o.default_text)
                  << (o.unit.empty() ? "" : " [" + o.unit + "]") << "  # " << o.doc << "\n";
      }
    }
    exit_code.value = std::cout ? 0 : 1;
  });
}

}  // namespace vantage::cli
