#pragma once

// The laws of chapters 3 and 4 fitted to a pushes.csv with their uncertainty
// (docs/methods.md sections 3 and 5): the distance laws, the direction law,
// the stiffness law, the force balance, the haptic map Tr_H and the
// manipulation comparison of Table 4.2, with the hybrid model's prediction
// and bootstrap intervals added to a fit.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushlab/io/csv_reader.h"
#include "pushlab/io/finger_table_reader.h"
#include "pushlab/io/push_table_reader.h"
#include "pushlab/models/direction_fit.h"
#include "pushlab/models/fit_result.h"
#include "pushlab/models/push_support_model.h"

namespace pushlab {

// A law this table cannot support (one distance, one push angle, no spring
// columns): why, without the file's name. The caller decides whether that
// skips the law or is an error about the file.
class LawUnsupported : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The fixed seed of add_bootstrap: the same resamples on every run.
constexpr std::uint64_t kBootstrapSeed = 20170;

// The sequence column of pushes.csv (manipulation sequences, kept apart in
// the figure of a fit over means), empty when the table has none.
std::vector<std::string> push_sequences(const CsvTable& csv);

// The rotation off the expected axis V_r' (docs/methods.md 3): with rot_deg
// = |V_r| and delta_deg its component on V_r', sqrt(max(0, rot_deg^2 -
// delta_deg^2)) (the max absorbs rounding when V_r lies on the axis).
double rotational_error_deg(double rot_deg, double delta_deg);

// rot_err_deg per push of the table (the rot_deg column of `csv`, the
// delta_deg of `table`, whose rows are csv's); NaN where either is missing
// (visual_ok = 0 makes delta_deg missing). Empty when csv has no rot_deg.
std::vector<double> rotational_errors_deg(const CsvTable& csv,
                                          const PushTable& table);

// pk1, delta_deg, rot_err_deg and trans_mm against distance_mm (over all
// pushes or over the means per distance). A feature no push has is left
// out with its reason appended to `skipped`; throws LawUnsupported when all
// are.
std::vector<FitResult> distance_laws(const CsvTable& csv,
                                     const PushTable& table, bool by_means,
                                     std::vector<std::string>& skipped);

// The force balance of section 4.6.2 (Fig. 4.31): the thumb's peak PDC
// against the sum of the index and ring fingers' (pdc_peak of
// fingers.csv), over the pushes of `csv` matched by (session, push_id). A
// push without all three values is left out and counted.
FitResult force_balance_law(const CsvTable& csv,
                            const FingerPeakTable& fingers);

// delta_deg against alpha_deg in the (theta, P_l) group with the most pushes
// over enough distinct alpha, narrowed to `theta` / `distance` when given;
// the other such groups go to FitResult::unfitted_groups.
FitResult direction_law(const PushTable& table, FitLoss loss, bool offset,
                        std::optional<double> theta,
                        std::optional<double> distance);

// The spring finger's zeroed PDC against its displacement (section
// 4.6.2): columns spring_disp_mm and spring_pdc, when the table has them.
FitResult stiffness_law(const CsvTable& csv);

// The haptic map Tr_H: delta_deg against [pk1, pk2, pk4, 1].
FitResult haptic_map(const PushTable& table);

// The comparison law (Table 4.2, docs/methods.md 5) of one manipulation
// table (`file` names it in the result).
FitResult comparison_law(const std::string& file, const CsvTable& csv,
                         const PushTable& table);

// The hybrid model's delta(alpha) = S_p / |C1 C2| cos(alpha) (Eq. 3.49)
// beside a direction law, at its group's P_l; other laws are left alone.
void add_model(FitResult& fit, const std::string& file,
               const PushSupportInput& model);

// Case-resampling bootstrap intervals from `resamples` resamples (none for
// 0), seeded with kBootstrapSeed.
void add_bootstrap(FitResult& fit, long resamples, FitLoss loss, bool offset);

}  // namespace pushlab
