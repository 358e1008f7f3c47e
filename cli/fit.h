#pragma once

// Shared by the files of `pushlab fit` (docs/cli.md): its outputs and
// figures of the fitted laws (pushlab/models/law_fits.h).

#include <string>
#include <vector>

#include "pushlab/models/fit_result.h"

namespace pushlab {

struct FitContext {
  std::string session;  // titles
  std::string input;    // the pushes.csv
};

std::string fits_csv(const std::vector<FitResult>& fits);
std::string fits_json(const std::vector<FitResult>& fits,
                      const std::vector<std::string>& skipped,
                      const FitContext& context);
// "pk1 = 3.79 [3.70, 3.88] distance_mm - 10.8 [...]"-style equation.
std::string equation_text(const FitResult& fit);

// OUT/<law>_<y>.png: data, fit, 95 % band, residual panel.
void plot_fit(const std::string& png_path, const FitResult& fit,
              const FitContext& context);
// OUT/comparison_trans_mm.png: position error against rotation of every
// compared manipulation, the maxima marked (Table 4.2).
void plot_comparison(const std::string& png_path,
                     const std::vector<const FitResult*>& fits);

}  // namespace pushlab
