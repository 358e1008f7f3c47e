// The tables of `pushlab learn`: curves.csv, paths.csv, summary.csv.

#include <cmath>

#include "learn.h"
#include "pushlab/io/csv_writer.h"
#include "pushlab/stats/student_t.h"

namespace pushlab {
namespace {

std::vector<std::string> header(const std::vector<LearnCell>& cells,
                                std::vector<std::string> rest) {
  if (cells.size() > 1) rest.insert(rest.begin(), {"algo", "rewards"});
  return rest;
}

std::optional<double> finite(double v) {
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

}  // namespace

std::string curves_csv(const std::vector<LearnCell>& cells) {
  CsvWriter w(header(cells, {"run", "episode", "reward", "baseline",
                             "visual_reward", "max_param"}));
  for (const LearnCell& c : cells) {
    for (size_t r = 0; r < c.runs.size(); ++r) {
      const LearningRun& run = c.runs[r];
      for (size_t j = 0; j < run.reward.size(); ++j) {
        if (cells.size() > 1) w.cell(c.algo).cell(c.rewards);
        w.cell(static_cast<long long>(r))
            .cell(static_cast<long long>(j) + 1)
            .cell(run.reward[j])
            .cell(finite(run.baseline[j]))
            .cell(run.visual[j])
            .cell(run.max_param[j]);
        w.end_row();
      }
    }
  }
  return w.text();
}

std::string paths_csv(const std::vector<LearnCell>& cells) {
  CsvWriter w(header(cells, {"run", "step", "x_mm", "y_mm", "z_mm"}));
  for (const LearnCell& c : cells) {
    for (size_t r = 0; r < c.runs.size(); ++r) {
      const auto& path = c.runs[r].path;
      for (size_t k = 0; k < path.size(); ++k) {
        if (cells.size() > 1) w.cell(c.algo).cell(c.rewards);
        w.cell(static_cast<long long>(r))
            .cell(static_cast<long long>(k))
            .cell(path[k][0])
            .cell(path[k][1])
            .cell(path[k][2]);
        w.end_row();
      }
    }
  }
  return w.text();
}

EpisodesSummary summarize_episodes(const std::vector<PlateauResult>& runs) {
  EpisodesSummary s;
  double sum = 0;
  for (const PlateauResult& r : runs)
    if (r.episodes) sum += static_cast<double>(*r.episodes), ++s.n;
  if (s.n == 0) return s;
  s.mean = sum / static_cast<double>(s.n);
  double ss = 0;
  for (const PlateauResult& r : runs)
    if (r.episodes)
      ss += std::pow(static_cast<double>(*r.episodes) - s.mean, 2);
  if (s.n >= 2) {
    s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
    const double h = student_t_quantile(0.975, static_cast<double>(s.n - 1)) *
                     s.sd / std::sqrt(static_cast<double>(s.n));
    s.ci_low = s.mean - h;
    s.ci_high = s.mean + h;
    s.has_interval = true;
  }
  return s;
}

std::string summary_csv(const std::vector<LearnCell>& cells) {
  CsvWriter w({"algo", "rewards", "measure", "run", "initial", "plateau",
               "threshold", "episodes_to_plateau", "runs", "sd", "ci_low",
               "ci_high"});
  for (const LearnCell& c : cells) {
    for (const char* measure : {"reward", "visual"}) {
      const auto& results = std::string(measure) == "reward" ? c.reward_plateau
                                                             : c.visual_plateau;
      double initial = 0, plateau = 0, threshold = 0;
      for (size_t r = 0; r < results.size(); ++r) {
        const PlateauResult& p = results[r];
        initial += p.initial;
        plateau += p.plateau;
        threshold += p.threshold;
        w.cell(c.algo).cell(c.rewards).cell(std::string(measure));
        w.cell(static_cast<long long>(r)).cell(p.initial).cell(p.plateau);
        w.cell(p.threshold);
        w.cell(p.episodes
                   ? std::optional<double>(static_cast<double>(*p.episodes))
                   : std::nullopt);
        w.cell("").cell("").cell("").cell("");
        w.end_row();
      }
      const double n = static_cast<double>(results.size());
      const EpisodesSummary s = summarize_episodes(results);
      auto opt = [](bool ok, double v) {
        return ok ? std::optional<double>(v) : std::nullopt;
      };
      w.cell(c.algo).cell(c.rewards).cell(std::string(measure)).cell("");
      w.cell(initial / n).cell(plateau / n).cell(threshold / n);
      w.cell(opt(s.n > 0, s.mean));
      w.cell(static_cast<long long>(s.n));
      w.cell(opt(s.has_interval, s.sd))
          .cell(opt(s.has_interval, s.ci_low))
          .cell(opt(s.has_interval, s.ci_high));
      w.end_row();
    }
  }
  return w.text();
}

}  // namespace pushlab
