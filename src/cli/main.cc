// biped: balance control of a biped's stance phase. See README.md.
#include <algorithm>
#include <iostream>

#include "cli/command.h"
#include "cli/flag_messages.h"
#include "biped/core/error.h"

int main(int argc, char** argv) {
  CLI::App app{
      "biped: identify joint parameters from logs, train a Q-learning balance controller on "
      "the calibrated plant, and run phase-transition scenarios of a biped's stance leg."};
  app.require_subcommand(1);
  auto& registry = biped::cli::commandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& c : registry) c.setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const biped::InputError& e) {
    std::cerr << "biped: error: " << biped::cli::flagMessage(e.what()) << "\n";
    return 2;
  } catch (const biped::SimulationError& e) {
    std::cerr << "biped: simulation failed: " << biped::cli::flagMessage(e.what()) << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "biped: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
