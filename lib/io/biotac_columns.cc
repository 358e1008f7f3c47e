// biotac.columns: native name -> the file's column (docs/session-format.md).
//
// A key maps one column, or with a `*` pattern a numbered family; the family's
// columns, in the order of their numbers (which must run without a gap), get
// the native numbering (pac from 0, electrodes from 1) whatever number the
// file starts at. Columns no key maps keep their own names, so a file with
// native names needs keys only for the columns that differ.

#include "pushlab/io/biotac_columns.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <set>

#include "pushlab/io/session_manifest.h"

namespace pushlab {
namespace {

// Where the messages of one plan point.
struct PlanContext {
  const std::vector<std::string>& header;
  const std::string& file;
  const std::string& manifest;
  InputProblems& problems;

  void at_key(const std::string& key, const std::string& message) const {
    problems.at_key(manifest, "biotac.columns." + key, message);
  }
};

// The file's columns for messages: up to 12 names, then how many in all.
std::string column_list(const std::vector<std::string>& header) {
  const size_t shown = std::min<size_t>(header.size(), 12);
  std::string out = fmt::format(
      "{}", fmt::join(header.begin(), header.begin() + shown, ", "));
  if (shown < header.size()) {
    out += fmt::format(", ... ({} in all)", header.size());
  }
  return out;
}

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(c));
  return text;
}

// A header name that differs from `name` only in case, for "did you mean".
std::string same_but_case(const std::vector<std::string>& header,
                          const std::string& name) {
  for (const std::string& h : header) {
    if (lower(h) == lower(name)) return h;
  }
  return "";
}

// The number `*` stands for when `name` matches `pattern`, or -1.
long long pattern_number(const std::string& pattern, const std::string& name) {
  const size_t star = pattern.find('*');
  const std::string prefix = pattern.substr(0, star);
  const std::string suffix = pattern.substr(star + 1);
  if (name.size() <= prefix.size() + suffix.size() ||
      name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return -1;
  }
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 9 ||
      !std::all_of(digits.begin(), digits.end(),
                   [](char c) { return c >= '0' && c <= '9'; })) {
    return -1;
  }
  return std::stoll(digits);
}

// The columns of family `key` that `pattern` matches, with their native
// names; nothing when they do not form one run of numbers.
std::vector<BiotacColumnPlan::Target> match_family(const PlanContext& ctx,
                                                   const std::string& key,
                                                   const std::string& pattern,
                                                   int first_number) {
  std::vector<std::pair<long long, int>> hits;  // number, column
  for (size_t c = 0; c < ctx.header.size(); ++c) {
    const long long n = pattern_number(pattern, ctx.header[c]);
    if (n >= 0) hits.push_back({n, static_cast<int>(c)});
  }
  if (hits.empty()) {
    ctx.at_key(key, fmt::format("pattern '{}' matches no column of {} (its "
                                "columns: {})",
                                pattern, ctx.file, column_list(ctx.header)));
    return {};
  }
  std::sort(hits.begin(), hits.end());
  for (size_t i = 1; i < hits.size(); ++i) {
    if (hits[i].first == hits[i - 1].first) {
      ctx.at_key(key, fmt::format("pattern '{}' matches both '{}' and '{}' as "
                                  "number {}",
                                  pattern, ctx.header[hits[i - 1].second],
                                  ctx.header[hits[i].second], hits[i].first));
      return {};
    }
    if (hits[i].first != hits[i - 1].first + 1) {
      ctx.at_key(key,
                 fmt::format("pattern '{}' matches numbers {} to {} with {} "
                             "missing; expected one run of numbers (the "
                             "family is renumbered from {} in order)",
                             pattern, hits.front().first, hits.back().first,
                             hits[i - 1].first + 1, first_number));
      return {};
    }
  }
  std::vector<BiotacColumnPlan::Target> out;
  for (const auto& [number, column] : hits) {
    out.push_back(
        {column,
         fmt::format("{}{}", key, first_number + (number - hits.front().first)),
         ""});
  }
  return out;
}

// The columns key maps: its one column, or its family.
std::vector<BiotacColumnPlan::Target> columns_of_key(const PlanContext& ctx,
                                                     const std::string& key,
                                                     const std::string& value) {
  const BiotacKey parsed = parse_biotac_key(key);
  if (value.find('*') != std::string::npos) {
    return match_family(ctx, key, value, parsed.first_number);
  }
  const auto it = std::find(ctx.header.begin(), ctx.header.end(), value);
  if (it == ctx.header.end()) {
    const std::string near = same_but_case(ctx.header, value);
    ctx.at_key(key, fmt::format("column '{}' is not in {} (its columns: {}){}",
                                value, ctx.file, column_list(ctx.header),
                                near.empty() ? ""
                                             : "; did you mean '" + near +
                                                   "'? names are exact"));
    return {};
  }
  return {{static_cast<int>(it - ctx.header.begin()), key,
           parsed.kind == BiotacKey::Kind::kPdc ? parsed.finger : ""}};
}

// Native name per column ("" for a column read by no name) after the keys;
// the unmapped columns keep their own names unless a key gave that name.
std::vector<std::string> native_names(const PlanContext& ctx,
                                      const BiotacReadOptions& options) {
  std::vector<std::string> native(ctx.header.size());
  std::vector<std::string> mapped_by(ctx.header.size());
  std::map<std::string, std::string> key_of_name;
  for (const auto& [key, value] : options.columns) {
    for (const auto& target : columns_of_key(ctx, key, value)) {
      std::string& by = mapped_by[target.column];
      if (!by.empty()) {
        ctx.at_key(key, fmt::format("column '{}' is mapped by key "
                                    "'biotac.columns.{}' too; expected one "
                                    "native name per column",
                                    ctx.header[target.column], by));
        continue;
      }
      by = key;
      native[target.column] = target.name;
      key_of_name[target.name] = key;
    }
  }
  for (size_t c = 0; c < ctx.header.size(); ++c) {
    if (!mapped_by[c].empty()) continue;
    const auto it = key_of_name.find(ctx.header[c]);
    if (it == key_of_name.end()) {
      native[c] = ctx.header[c];
      continue;
    }
    ctx.at_key(it->second,
               fmt::format("{} has a column '{}' of its own, and this key "
                           "gives that name to another column; expected one "
                           "column per native name",
                           ctx.file, ctx.header[c]));
  }
  return native;
}

// "; column 'x' looks like the time: add `...` to session.yaml", or "".
std::string hint(const std::string& column, const std::string& what,
                 const std::string& yaml, const std::string& where) {
  if (column.empty()) return "";
  return fmt::format("; column '{}' looks like {}: add `{}` to {}", column,
                     what, yaml, where);
}

void report_missing(const PlanContext& ctx, const BiotacColumnPlan& plan,
                    long header_line, const std::string& push_finger,
                    const BiotacReadOptions& options,
                    const std::vector<std::string>& own_names) {
  const bool mapped = !options.columns.empty();
  const BiotacColumnGuess guess = guess_biotac_columns(own_names);
  const std::string pdc_name = push_finger + "_pdc";
  const std::string time_yaml =
      mapped ? "t: " + guess.time
             : biotac_columns_yaml({guess.time, "", "", "", "", "", guess.unit},
                                   push_finger);
  const std::string pdc_yaml =
      mapped ? pdc_name + ": " + guess.pdc
             : biotac_columns_yaml({"", guess.pdc, "", "", "", "", ""},
                                   push_finger);
  const std::string where = mapped ? "biotac.columns" : ctx.manifest;
  // A key that failed has its own message; "maps no column" would repeat it.
  const auto has_key = [&](const std::string& key) {
    return std::any_of(options.columns.begin(), options.columns.end(),
                       [&](const auto& entry) { return entry.first == key; });
  };
  bool hinted = false;
  if (plan.time_column < 0 && !has_key("t")) {
    const std::string h = hint(guess.time, "the time", time_yaml, where);
    hinted = hinted || !h.empty();
    if (mapped) {
      ctx.problems.at_key(ctx.manifest, "biotac.columns",
                          fmt::format("maps no column to t, and {} has no "
                                      "column 't'{}",
                                      ctx.file, h));
    } else {
      ctx.problems.at_line(header_line, "missing required column 't'" + h);
    }
  }
  std::set<std::string> fingers;  // sorted, as BiotacLog::pdc
  for (const auto& target : plan.targets) {
    if (!target.pdc_finger.empty()) fingers.insert(target.pdc_finger);
  }
  if (!fingers.count(push_finger) && !has_key(pdc_name)) {
    const std::string h = hint(guess.pdc, "a PDC", pdc_yaml, where);
    hinted = hinted || !h.empty();
    const std::string present =
        fingers.empty() ? "none" : fmt::format("{}", fmt::join(fingers, ", "));
    if (mapped) {
      ctx.problems.at_key(
          ctx.manifest, "biotac.columns",
          fmt::format("maps no column to {0}, the PDC of push_finger {1}, and "
                      "{2} has no column '{0}' (PDC columns present: {3}){4}",
                      pdc_name, push_finger, ctx.file, present, h));
    } else {
      ctx.problems.at_line(
          header_line,
          fmt::format("missing column '{}' for push_finger {} (PDC columns "
                      "present: {}){}",
                      pdc_name, push_finger, present, h));
    }
  }
  const std::string all_yaml = biotac_columns_yaml(guess, push_finger);
  if (hinted && !mapped && all_yaml != time_yaml && all_yaml != pdc_yaml) {
    ctx.problems.note(fmt::format(
        "all of {}'s BioTac columns as push_finger {}'s, read without editing "
        "the file (docs/session-format.md, biotac.columns): `{}`",
        ctx.file, push_finger, all_yaml));
  }
}

}  // namespace

BiotacKey parse_biotac_key(const std::string& key) {
  using Kind = BiotacKey::Kind;
  BiotacKey k;
  if (key == "t") {
    k.kind = Kind::kTime;
    return k;
  }
  const size_t us = key.find('_');
  const auto& fingers = finger_names();
  if (us == std::string::npos ||
      std::find(fingers.begin(), fingers.end(), key.substr(0, us)) ==
          fingers.end()) {
    return k;
  }
  const std::string field = key.substr(us + 1);
  if (field == "pdc") {
    k.kind = Kind::kPdc;
  } else if (field == "tdc" || field == "tac") {
    k.kind = Kind::kScalar;
  } else if (field == "pac") {
    k.kind = Kind::kFamily;
  } else if (field == "e") {
    k.kind = Kind::kFamily;
    k.first_number = 1;
    k.pattern_required = true;
  } else {
    return k;
  }
  k.finger = key.substr(0, us);
  return k;
}

std::string biotac_keys_allowed() {
  return "t, <finger>_pdc, <finger>_tdc, <finger>_tac, <finger>_pac, "
         "<finger>_e with finger one of th ff mf rf lf";
}

BiotacColumnPlan plan_biotac_columns(const std::vector<std::string>& header,
                                     const std::string& file, long header_line,
                                     const std::string& push_finger,
                                     const BiotacReadOptions& options,
                                     InputProblems& problems) {
  const PlanContext ctx{header, file, options.manifest, problems};
  const std::vector<std::string> native = native_names(ctx, options);
  const auto& fingers = finger_names();
  BiotacColumnPlan plan;
  std::vector<std::string> own_names;  // columns no key maps, for the hints
  for (size_t c = 0; c < header.size(); ++c) {
    const std::string& name = native[c];
    if (name == header[c]) own_names.push_back(name);
    if (name.empty()) continue;
    if (name == "t") {
      plan.time_column = static_cast<int>(c);
      continue;
    }
    const size_t us = name.find('_');
    const bool pdc = us != std::string::npos && name.substr(us) == "_pdc" &&
                     std::find(fingers.begin(), fingers.end(),
                               name.substr(0, us)) != fingers.end();
    plan.targets.push_back(
        {static_cast<int>(c), name, pdc ? name.substr(0, us) : ""});
  }
  report_missing(ctx, plan, header_line, push_finger, options, own_names);
  return plan;
}

}  // namespace pushlab
