// pushlab covariance PUSHES.csv -o OUT: the covariance diagram of the push
// parameters and features (Figs. 4.15, 4.28, 4.29) on its own, over all
// pushes and, for a table of several manipulation sequences, per sequence
// (Fig. 4.15 shows the multi-distance experiment's sequences): for tables
// without a grid of directions, which reward-map is not for.

#include <fmt/format.h>

#include <map>
#include <memory>

#include "command.h"
#include "pushlab/io/csv_reader.h"
#include "pushlab/io/input_error.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/io/provenance.h"
#include "pushlab/io/push_table_reader.h"
#include "reward_map.h"
#include "usage_error.h"
#include "vector_option.h"

namespace pushlab {
namespace {

struct CovarianceArgs {
  std::string pushes, out, manipulation, axis;
  CommonOptions common;
};

// The expected axis marks δ's pair with V_r' as one that holds by
// construction; it comes from --axis, else the manipulation's.
Vec3 expected_axis(const CovarianceArgs& args) {
  if (args.manipulation.empty() && args.axis.empty()) {
    throw UsageError(
        "give --manipulation yaw|pitch or --axis x,y,z: the expected axis "
        "V_r' that delta_deg was computed about");
  }
  RewardOverrides given;
  given.manipulation = args.manipulation;
  given.axis = parse_vec3(args.axis, "--axis");
  // Only the axis is used here; the other settings need not be given.
  if (given.manipulation.empty()) {
    given.pk_ref = given.pk_weights = Vec3{1, 1, 1};
    given.w_h = given.w_v = 1;
  }
  return resolve_reward_settings(given).axis;
}

// Rows by their `sequence` (0 for a table without the column).
std::map<long, std::vector<PushRow>> by_sequence(const CsvTable& csv,
                                                 const PushTable& table) {
  std::map<long, std::vector<PushRow>> groups;
  const int column = csv.column("sequence");
  for (size_t r = 0; r < table.rows.size(); ++r) {
    long sequence = 0;
    if (column >= 0) {
      const auto v = csv.optional_number(r, column);
      if (!v || *v != static_cast<double>(static_cast<long>(*v))) {
        throw_at_line(csv.file, table.rows[r].line,
                      "sequence: expected an integer");
      }
      sequence = static_cast<long>(*v);
    }
    groups[sequence].push_back(table.rows[r]);
  }
  return groups;
}

void write_diagram(OutputDir& out, const std::string& prefix,
                   const std::vector<PushRow>& rows, const Vec3& axis,
                   const MapContext& context) {
  const DiagramColumns columns = diagram_columns(rows, axis);
  const CovarianceTables tables = covariance_tables(columns);
  out.write_text(prefix + "covariance.csv", tables.covariance_csv);
  out.write_text(prefix + "correlation.csv", tables.correlation_csv);
  plot_covariance_diagram(out.path(prefix + "covariance.png").string(), columns,
                          context, rows.size());
}

int run_covariance(const CovarianceArgs& args) {
  Provenance provenance("covariance", command_line());
  const Vec3 axis = expected_axis(args);
  const CsvTable csv = read_csv(args.pushes);
  const PushTable table = read_push_table(csv);
  if (table.rows.empty())
    throw_in_file(args.pushes, "no pushes: the table has only a header");
  const std::map<long, std::vector<PushRow>> sequences =
      by_sequence(csv, table);
  const std::string session = table_session_name(table);
  const std::string axis_text =
      fmt::format("V_r' = [{:.3g}, {:.3g}, {:.3g}]", axis[0] + 0.0,
                  axis[1] + 0.0, axis[2] + 0.0);

  OutputDir out(args.out);
  write_diagram(out, "", table.rows, axis,
                {session, fmt::format("all {} pushes; {}", table.rows.size(),
                                      axis_text)});
  if (sequences.size() > 1) {
    for (const auto& [sequence, rows] : sequences) {
      write_diagram(out, fmt::format("sequence_{}/", sequence), rows, axis,
                    {session, fmt::format("sequence {}: {} pushes; {}",
                                          sequence, rows.size(), axis_text)});
    }
  }
  if (!args.common.quiet) {
    fmt::print(
        "covariance: {} pushes{} -> {}\n", table.rows.size(),
        sequences.size() > 1
            ? fmt::format(", and each of {} sequences apart", sequences.size())
            : "",
        args.out);
  }
  provenance.add_input(args.pushes);
  provenance.set_option("manipulation", args.manipulation);
  provenance.set_option("axis", axis);
  out.write_text("provenance.json", provenance.dump());
  out.commit();
  return 0;
}

}  // namespace

std::function<int()> setup_covariance_command(CLI::App& sub) {
  auto a = std::make_shared<CovarianceArgs>();
  sub.add_option("pushes", a->pushes, "pushes.csv (pushlab extract's output)")
      ->required();
  sub.add_option("-o,--out", a->out, "Output directory")->required();
  sub.add_option("--manipulation", a->manipulation,
                 "yaw or pitch: its expected axis V_r' (docs/methods.md 2)")
      ->check(CLI::IsMember({"yaw", "pitch"}));
  sub.add_option("--axis", a->axis,
                 "Expected rotation axis V_r' = x,y,z (the session's "
                 "expected_axis): marks delta's pair with it as holding by "
                 "construction");
  add_common_options(sub, a->common);
  return [a] { return run_covariance(*a); };
}

}  // namespace pushlab
