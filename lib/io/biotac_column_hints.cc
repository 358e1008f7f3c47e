// Guesses a biotac.columns mapping from a foreign header, for the messages
// that say how to read a file pushlab does not know by its names. A guess is
// only ever proposed to the user, never applied.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>

#include "pushlab/io/biotac_columns.h"
#include "pushlab/io/session_manifest.h"

namespace pushlab {
namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(c));
  return text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool ends_with(const std::string& text, const std::string& end) {
  return text.size() >= end.size() &&
         text.compare(text.size() - end.size(), end.size(), end) == 0;
}

// "ms" for "stamp_ms", "t [ms]", "time(ms)"; "" for seconds or no unit.
std::string unit_in_name(const std::string& name) {
  for (const char* unit : {"ms", "us", "ns"}) {
    const std::string u = unit;
    if (ends_with(name, "_" + u) || ends_with(name, "[" + u + "]") ||
        ends_with(name, "(" + u + ")")) {
      return u;
    }
  }
  return "";
}

// A name's text before its trailing digits ("pac" of "pac12"); "" when it
// does not end in digits or is all digits.
std::string numbered_prefix(const std::string& name) {
  size_t end = name.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(name[end - 1]))) {
    --end;
  }
  return end == name.size() ? "" : name.substr(0, end);
}

// A YAML plain scalar where one is safe in a flow mapping, else quoted.
std::string yaml_scalar(const std::string& text) {
  const bool plain = !text.empty() && text.front() != '*' &&
                     text.front() != '-' &&
                     std::all_of(text.begin(), text.end(), [](char c) {
                       return std::isalnum(static_cast<unsigned char>(c)) ||
                              c == '_' || c == '.' || c == '*' || c == '-';
                     });
  if (plain) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// "ff_pdc", "th_e3": a name already native, which no guess renames.
bool has_finger_prefix(const std::string& name) {
  const size_t us = name.find('_');
  if (us == std::string::npos) return false;
  const auto& fingers = finger_names();
  return std::find(fingers.begin(), fingers.end(), name.substr(0, us)) !=
         fingers.end();
}

}  // namespace

BiotacColumnGuess guess_biotac_columns(const std::vector<std::string>& header) {
  BiotacColumnGuess g;
  for (const std::string& name : header) {
    if (has_finger_prefix(name)) continue;
    const std::string l = lower(name);
    const std::string prefix = lower(numbered_prefix(name));
    if (g.time.empty() && (contains(l, "time") || contains(l, "stamp") ||
                           l == "sec" || l == "secs" || l == "seconds")) {
      g.time = name;
      g.unit = unit_in_name(l);
    } else if (!prefix.empty() && contains(prefix, "pac")) {
      if (g.pac.empty()) g.pac = numbered_prefix(name) + "*";
    } else if (!prefix.empty() &&
               (prefix.rfind("ele", 0) == 0 || contains(prefix, "electrode") ||
                prefix == "e")) {
      if (g.e.empty()) g.e = numbered_prefix(name) + "*";
    } else if (g.pdc.empty() && contains(l, "pdc")) {
      g.pdc = name;
    } else if (g.tdc.empty() && contains(l, "tdc")) {
      g.tdc = name;
    } else if (g.tac.empty() && contains(l, "tac")) {
      g.tac = name;
    }
  }
  return g;
}

std::string biotac_columns_yaml(const BiotacColumnGuess& guess,
                                const std::string& finger) {
  std::vector<std::string> entries;
  const auto add = [&](const std::string& key, const std::string& column) {
    if (!column.empty()) entries.push_back(key + ": " + yaml_scalar(column));
  };
  add("t", guess.time);
  add(finger + "_pdc", guess.pdc);
  add(finger + "_tdc", guess.tdc);
  add(finger + "_tac", guess.tac);
  add(finger + "_pac", guess.pac);
  add(finger + "_e", guess.e);
  const std::string unit =
      guess.unit.empty() ? "" : "time_unit: " + guess.unit + ", ";
  return fmt::format("biotac: {{{}columns: {{{}}}}}", unit,
                     fmt::join(entries, ", "));
}

}  // namespace pushlab
