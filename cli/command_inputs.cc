// The inputs of a command line, for the check that its output directory is
// apart from them.

#include <filesystem>

#include "command.h"
#include "pushlab/io/output_apart.h"

namespace pushlab {

void refuse_output_among_inputs(CLI::App& sub, const CommandSpec& spec) {
  // The chosen command and its chosen subcommand (simulate train).
  std::vector<CLI::App*> chain{&sub};
  for (CLI::App* app = &sub; !app->get_subcommands().empty();) {
    app = app->get_subcommands().front();
    chain.push_back(app);
  }
  std::string out;
  std::vector<std::filesystem::path> inputs;
  for (CLI::App* app : chain) {
    const CLI::Option* o = app->get_option_no_throw("--out");
    if (o && o->count() > 0) out = o->results().front();
    for (const std::string& name : spec.inputs) {
      const CLI::Option* in = app->get_option_no_throw(name);
      if (!in) continue;
      for (const std::string& value : in->results()) inputs.emplace_back(value);
    }
  }
  if (!out.empty()) check_output_apart(out, inputs);
}

}  // namespace pushlab
