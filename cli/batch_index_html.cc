// REPORT/index.html of `pushlab batch` / `pushlab merge`: one static,
// self-contained page (no script, no network): the summary table, then the
// failed sessions with their errors, then a section per session with its
// key numbers and its figures as thumbnails linking the full PNGs.

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "batch.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/io/output_dir.h"
#include "pushlab/rewards/reward_map.h"
#include "pushlab/version.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace pushlab {
namespace {

constexpr int kThumbWidth = 360;

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A relative path as a URL: every byte outside the unreserved set encoded.
std::string url(const std::string& relative) {
  std::string out;
  for (const unsigned char c : relative) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' ||
        c == '/') {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("%{:02X}", c);
    }
  }
  return out;
}

// The figures of a session's report, in step order (extract, reward-map,
// fit), each folder's files sorted; thumbs/ is not a figure.
std::vector<std::string> figures(const fs::path& session_report) {
  std::vector<std::string> found;
  if (!fs::is_directory(session_report)) return found;
  // The steps' folders in the order of a plan, then any other but thumbs/.
  std::vector<std::string> steps{"extract",       "reward-map", "covariance",
                                 "fit",           "fit-means",  "simulate",
                                 "repeatability", "robustness"};
  std::vector<std::string> others;
  for (const auto& e : fs::directory_iterator(session_report)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && name != "thumbs" &&
        std::find(steps.begin(), steps.end(), name) == steps.end()) {
      others.push_back(name);
    }
  }
  std::sort(others.begin(), others.end());
  steps.insert(steps.end(), others.begin(), others.end());
  for (const std::string& step : steps) {
    const fs::path dir = session_report / step;
    if (!fs::is_directory(dir)) continue;
    std::vector<std::string> here;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == ".png") {
        here.push_back(e.path().lexically_relative(session_report).string());
      }
    }
    std::sort(here.begin(), here.end());
    found.insert(found.end(), here.begin(), here.end());
  }
  return found;
}

std::string thumb_name(const std::string& figure) {
  std::string name = figure;
  std::replace(name.begin(), name.end(), '/', '_');
  return "thumbs/" + name;
}

std::string number(const std::map<std::string, json>& row,
                   const std::string& key, int digits = 3) {
  const auto it = row.find(key);
  if (it == row.end() || !it->second.is_number()) return "–";
  if (it->second.is_number_integer()) {
    return std::to_string(it->second.get<long long>());
  }
  return fmt::format("{:.{}g}", it->second.get<double>(), digits);
}

// "3.73 [3.56, 3.90]"
std::string with_interval(const std::map<std::string, json>& row,
                          const std::string& stem) {
  if (!row.count(stem)) return "–";
  std::string text = number(row, stem);
  if (row.count(stem + "_ci_low") && row.count(stem + "_ci_high")) {
    text += fmt::format(" [{}, {}]", number(row, stem + "_ci_low"),
                        number(row, stem + "_ci_high"));
  }
  return text;
}

std::string best_text(const std::map<std::string, json>& row) {
  if (!row.count("best_r_total")) return "–";
  std::string where = fmt::format("({}, {})", number(row, "best_theta_deg"),
                                  number(row, "best_alpha_deg"));
  if (row.count("best_distance_mm")) {
    where += fmt::format(" at {} mm", number(row, "best_distance_mm"));
  }
  return fmt::format("{} → {}", where, number(row, "best_r_total"));
}

std::string percent(const std::map<std::string, json>& row,
                    const std::string& key) {
  const auto it = row.find(key);
  if (it == row.end() || !it->second.is_number()) return "–";
  return fmt::format("{:.1f} %", 100 * it->second.get<double>());
}

constexpr const char* kStyle = R"(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 2em; color: #222; max-width: 1400px; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { margin-top: 1.6em; border-bottom: 1px solid #bbb; padding-bottom: 0.2em; }
h3 { margin-bottom: 0.3em; }
table { border-collapse: collapse; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.failed td { background: #fde8e8; }
.status-ok { color: #1a7f37; font-weight: bold; }
.status-failed { color: #b42318; font-weight: bold; }
.error { font-family: "DejaVu Sans Mono", monospace; background: #fde8e8; padding: 0.5em; white-space: pre-wrap; }
.figures { display: flex; flex-wrap: wrap; gap: 0.8em; }
.figures figure { margin: 0; }
.figures img { border: 1px solid #ccc; }
.figures figcaption { font-size: 0.8em; color: #555; max-width: 360px; overflow-wrap: anywhere; }
.links { font-size: 0.9em; }
)";

void session_section(std::string& html, const fs::path& report,
                     const SessionOutcome& o) {
  const fs::path dir = report / o.id;
  html += fmt::format(
      "<section id=\"{}\">\n<h3>{} <span class=\"status-{}\">{}</span></h3>\n",
      escape("s-" + o.id), escape(o.id), o.ok ? "ok" : "failed",
      o.ok ? "ok" : "failed");
  html += fmt::format(
      "<p>{}{}{} — <code>{}</code></p>\n",
      escape(o.experiment.empty() ? "unknown experiment" : o.experiment),
      o.manipulation.empty() ? "" : ", ", escape(o.manipulation),
      escape(o.dir));
  if (!o.ok) {
    html += fmt::format("<div class=\"error\">{}</div>\n", escape(o.error));
  }
  const auto& r = o.summary;
  if (r.count("pushes")) {
    html += "<table>\n";
    const auto line = [&](const std::string& name, const std::string& value) {
      html += fmt::format("<tr><th>{}</th><td class=\"num\">{}</td></tr>\n",
                          escape(name), escape(value));
    };
    line("pushes (usable, slips)",
         fmt::format("{} ({}, {})", number(r, "pushes"), number(r, "usable"),
                     number(r, "slips")));
    line("frames with the tag",
         fmt::format("{} of {}", percent(r, "detected_frac"),
                     number(r, "frames")));
    line("median reprojection error (px)", number(r, "reproj_px_median"));
    line("mean tracked fraction of a push", percent(r, "tracked_frac_mean"));
    if (r.count("best_r_total")) {
      line(fmt::format("best direction (θ, α) (deg) → {}",
                       reward_names(RewardKind::kCombined).symbol),
           best_text(r));
    }
    if (r.count("repeat_commands")) {
      line("repeated commands; largest CV of pk1, δ",
           fmt::format("{}; {}, {}", number(r, "repeat_commands"),
                       percent(r, "pk1_cv_max"), percent(r, "delta_cv_max")));
    }
    if (r.count("disturbances")) {
      line("disturbances found (grasp held)",
           fmt::format("{} ({})", number(r, "disturbances"),
                       number(r, "disturbances_held")));
    }
    const std::pair<const char*, const char*> laws[] = {
        {"pk1_slope", "pk1 slope (counts/s per mm) [95 % CI]"},
        {"delta_slope", "δ slope (deg/mm) [95 % CI]"},
        {"trans_slope", "translation slope (mm/mm) [95 % CI]"},
        {"amplitude_deg", "direction amplitude A (deg) [95 % CI]"},
        {"phase_deg", "direction phase φ = best α (deg) [95 % CI]"},
        {"rot_err_slope", "rotational error ε slope (deg/mm) [95 % CI]"},
        {"stiffness_slope", "spring stiffness (PDC per mm) [95 % CI]"},
        {"force_balance_slope",
         "force balance PDC_th / (PDC_ff + PDC_rf) [95 % CI]"}};
    for (const auto& [stem, label] : laws) {
      if (r.count(stem)) line(label, with_interval(r, stem));
    }
    html += "</table>\n";
  }
  std::vector<std::pair<std::string, std::string>> links{{"log", "log.txt"}};
  for (const auto& [name, file] :
       std::vector<std::pair<std::string, std::string>>{
           {"pushes.csv", "extract/pushes.csv"},
           {"track.csv", "extract/track.csv"},
           {"reward_grid.csv", "reward-map/reward_grid.csv"},
           {"fits.csv", "fit/fits.csv"}}) {
    if (fs::exists(dir / file)) links.push_back({name, file});
  }
  html += "<p class=\"links\">";
  for (size_t k = 0; k < links.size(); ++k) {
    html +=
        fmt::format("{}<a href=\"{}\">{}</a>", k ? " · " : "",
                    url(o.id + "/" + links[k].second), escape(links[k].first));
  }
  html += "</p>\n";
  const std::vector<std::string> figs = figures(dir);
  if (!figs.empty()) {
    html += "<div class=\"figures\">\n";
    for (const std::string& f : figs) {
      const std::string thumb = thumb_name(f);
      std::string size;
      const cv::Mat t =
          cv::imread((dir / thumb).string(), cv::IMREAD_UNCHANGED);
      if (!t.empty())
        size = fmt::format(" width=\"{}\" height=\"{}\"", t.cols, t.rows);
      const std::string src = fs::exists(dir / thumb) ? thumb : f;
      html += fmt::format(
          "<figure><a href=\"{}\"><img src=\"{}\" alt=\"{}\"{}></a>"
          "<figcaption>{}</figcaption></figure>\n",
          url(o.id + "/" + f), url(o.id + "/" + src), escape(f), size,
          escape(f));
    }
    html += "</div>\n";
  }
  html += "</section>\n";
}

}  // namespace

void make_thumbnails(const fs::path& session_report) {
  for (const std::string& f : figures(session_report)) {
    const cv::Mat image =
        cv::imread((session_report / f).string(), cv::IMREAD_COLOR);
    if (image.empty()) continue;
    const double scale =
        std::min(1.0, static_cast<double>(kThumbWidth) / image.cols);
    cv::Mat thumb;
    cv::resize(
        image, thumb,
        cv::Size(
            std::max(1, static_cast<int>(std::lround(image.cols * scale))),
            std::max(1, static_cast<int>(std::lround(image.rows * scale)))),
        0, 0, cv::INTER_AREA);
    const fs::path out = session_report / thumb_name(f);
    fs::create_directories(out.parent_path());
    // Encoded here and written with a check: cv::imwrite says nothing on a
    // full disk and leaves a cut file.
    std::vector<std::uint8_t> png;
    if (!cv::imencode(".png", thumb, png)) continue;
    write_file_atomic(out, std::string(png.begin(), png.end()));
  }
}

namespace {

// Table 4.2 per group: max rotation, position error there and their ratio
// for the enhanced and the virtual-frame manipulation.
void groups_section(std::string& html,
                    const std::vector<GroupComparison>& comparisons) {
  if (comparisons.empty()) return;
  html +=
      "<h2>Enhanced vs virtual frame (Table 4.2)</h2>\n<table>\n<tr>"
      "<th>group</th><th>manipulation</th><th>session</th>"
      "<th>max rotation (deg)</th><th>position error (mm)</th>"
      "<th>error per degree (mm/deg)</th></tr>\n";
  for (const GroupComparison& c : comparisons) {
    std::map<std::string, json> values(c.values.begin(), c.values.end());
    if (!c.ok) {
      html += fmt::format(
          "<tr><td>{}</td><td colspan=\"5\">not compared: {}</td></tr>\n",
          escape(c.group), escape(c.error));
      continue;
    }
    for (const auto& [table, id] :
         {std::pair<std::string, std::string>{"enhanced", c.enhanced},
          {"virtual_frame", c.virtual_frame}}) {
      html += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td>"
          "<td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
          escape(c.group), table == "enhanced" ? "enhanced" : "virtual frame",
          escape(id),
          escape(with_interval(values, table + "_max_rotation_deg")),
          escape(with_interval(values, table + "_position_error_mm")),
          escape(with_interval(values, table + "_mm_per_deg")));
    }
  }
  html +=
      "</table>\n<p>Mean over each session's manipulations (sequences) with "
      "its 95 % interval; every number is in <a "
      "href=\"groups.csv\">groups.csv</a>.</p>\n";
}

}  // namespace

std::string index_html(const fs::path& report,
                       const std::vector<SessionOutcome>& outcomes,
                       const std::vector<GroupComparison>& comparisons,
                       const std::string& title) {
  long failed = 0;
  for (const SessionOutcome& o : outcomes) failed += !o.ok;
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>{}</title>\n<link rel=\"icon\" "
      "href=\"data:,\">\n<style>{}</style>\n"
      "</head>\n<body>\n<h1>{}</h1>\n",
      escape(title), kStyle, escape(title));
  html += fmt::format(
      "<p>{} sessions: {} ok, {} failed. Written by pushlab {}; every number "
      "is in <a href=\"summary.csv\">summary.csv</a> and each session's "
      "folder.</p>\n",
      outcomes.size(), outcomes.size() - failed, failed, kVersion);

  // Failures first: they are what a reader must act on.
  std::vector<const SessionOutcome*> order;
  for (const SessionOutcome& o : outcomes)
    if (!o.ok) order.push_back(&o);
  for (const SessionOutcome& o : outcomes)
    if (o.ok) order.push_back(&o);

  html += fmt::format(
      "<h2>Summary</h2>\n<table>\n<tr><th>session</th><th>experiment</th>"
      "<th>status</th><th>pushes</th><th>usable</th><th>slips</th>"
      "<th>tag found</th><th>best (θ, α) → {}</th>"
      "<th>δ slope (deg/mm)</th><th>A (deg)</th><th>φ (deg)</th></tr>\n",
      reward_names(RewardKind::kCombined).symbol);
  for (const SessionOutcome* o : order) {
    const auto& r = o->summary;
    html += fmt::format(
        "<tr{}><td><a href=\"#{}\">{}</a></td><td>{}</td><td "
        "class=\"status-{}\">{}</td>"
        "<td class=\"num\">{}</td><td class=\"num\">{}</td><td "
        "class=\"num\">{}</td>"
        "<td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
        o->ok ? "" : " class=\"failed\"", url("s-" + o->id), escape(o->id),
        escape(o->experiment), o->ok ? "ok" : "failed", o->ok ? "ok" : "failed",
        number(r, "pushes"), number(r, "usable"), number(r, "slips"),
        percent(r, "detected_frac"), escape(best_text(r)),
        escape(with_interval(r, "delta_slope")),
        escape(with_interval(r, "amplitude_deg")),
        escape(with_interval(r, "phase_deg")));
  }
  html += "</table>\n";
  groups_section(html, comparisons);
  if (failed > 0) {
    html += "<h2>Failed sessions</h2>\n";
    for (const SessionOutcome* o : order) {
      if (!o->ok) session_section(html, report, *o);
    }
  }
  html += "<h2>Sessions</h2>\n";
  for (const SessionOutcome* o : order) {
    if (o->ok) session_section(html, report, *o);
  }
  html += "</body>\n</html>\n";
  return html;
}

}  // namespace pushlab
