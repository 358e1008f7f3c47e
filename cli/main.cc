#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>

#include "command.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/jobs.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/version.h"
#include "usage_error.h"

namespace pushlab {
namespace {
std::vector<std::string> g_command_line;
}

void add_common_options(CLI::App& sub, CommonOptions& options) {
  sub.add_option("-j,--jobs", options.jobs,
                 "Worker threads (default: all cores)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            size_t used = 0;
            long n = -1;
            try {
              n = std::stol(text, &used);
            } catch (const std::exception&) {
            }
            if (used == text.size() && n > 100000) {
              return "expected at most 100000 jobs, got '" + text + "'";
            }
            if (used == text.size() && n >= 0) return "";
            return "expected a whole number >= 0 (0: all cores), got '" + text +
                   "'";
          },
          "N>=0"));
  sub.add_flag("-q,--quiet", options.quiet, "Only errors on stderr");
  sub.add_flag("-v,--verbose", options.verbose, "More detail on stderr");
  sub.callback([&options] {
    spdlog::set_level(options.quiet     ? spdlog::level::err
                      : options.verbose ? spdlog::level::debug
                                        : spdlog::level::info);
  });
}

int resolved_jobs(const CommonOptions& options) {
  return resolve_jobs(options.jobs);
}

const std::vector<std::string>& command_line() { return g_command_line; }

void set_command_line(int argc, char** argv) {
  g_command_line.assign(argv, argv + argc);
}

}  // namespace pushlab

int main(int argc, char** argv) {
  using namespace pushlab;
  set_command_line(argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_st("pushlab"));
  spdlog::set_pattern("pushlab: %^%l%$: %v");

  CLI::App app{
      "pushlab: analysis of push-and-support in-hand manipulation "
      "sessions"};
  app.set_version_flag("--version", std::string("pushlab ") + kVersion + " (" +
                                        kGitRevision + ")");
  app.require_subcommand(1);
  std::function<int()> run;
  std::vector<std::function<int()>> runners(command_table().size());
  std::vector<CLI::App*> subs(command_table().size());
  size_t chosen = 0;
  for (size_t i = 0; i < command_table().size(); ++i) {
    const CommandSpec& spec = command_table()[i];
    CLI::App* sub = app.add_subcommand(spec.name, spec.summary);
    runners[i] = spec.setup(*sub);
    subs[i] = sub;
    // parse_complete: final_callback is where add_common_options sets the log
    // level.
    sub->parse_complete_callback([&run, &runners, &chosen, i] {
      run = runners[i];
      chosen = i;
    });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushlab: error: %s\n", e.what());
    return 2;
  }
  try {
    if (!run) return 2;
    refuse_output_among_inputs(*subs[chosen], command_table()[chosen]);
    return run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "pushlab: error: %s\n", e.what());
    return 2;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "pushlab: error: %s\n", e.what());
    return 2;
  } catch (const SettingError& e) {
    std::fprintf(stderr, "pushlab: error: %s\n",
                 e.describe(option_for_field).c_str());
    return 2;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "pushlab: error: %s\n",
                 name_outputs_as_final(e.what()).c_str());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "pushlab: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushlab: error: %s\n", e.what());
    return 1;
  }
}
