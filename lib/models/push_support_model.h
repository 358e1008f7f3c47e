#pragma once

// The analytic push-and-support models of thesis chapter 3 (docs/methods.md 4):
// single support (3.23-3.28), hybrid support (3.34-3.51), error transfer
// (3.57-3.65), virtual frame (2.1, 2.2) and the enhanced model (3.67,
// 3.68). Lengths in mm, angles in degrees, stiffnesses in N/mm, forces in
// N; the equations' small-angle delta is in radians inside, degrees out.

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace pushlab {

// The single support model's contact and stiffness parameters (3.3).
struct SingleSupportInput {
  double theta_deg = 0;                 // push angle theta to x_W (3.21)
  double support_normal_n_per_mm = 0;   // K_s^n
  double support_tangent_n_per_mm = 0;  // K_s^t
  double contact_normal_n_per_mm = 0;   // K_d^n
  double rolling_friction = 0;          // C_rr, f_p^t = C_rr f_p^n (3.25)
  double deformation_n_mm_per_rad = 0;  // C_d, tau = C_d gamma (3.26)
};

// Contact errors of the push finger (x, y) and the fixed support (y) (3.58).
struct ContactErrors {
  std::array<double, 2> push_mm{};
  double fixed_y_mm = 0;
};

struct PushSupportInput {
  // (a_i, b_i) of C1 (push), C2 (fixed support), C3 (spring support) in C_O.
  std::array<double, 2> push_mm{}, fixed_mm{}, spring_mm{};
  double spring_n_per_mm = 0;   // K_s (3.35)
  double fixed_y_n_per_mm = 0;  // K_2^y (3.41)
  double alpha_deg = 0;         // push angle to x_1 (3.29)
  double distance_mm = 0;       // S_p
  std::optional<SingleSupportInput> single_support;
  std::optional<ContactErrors> errors;
  std::optional<std::array<double, 3>> grasp_forces_n;  // f_di (2.2)
};

// One prediction; value none where the model's denominator vanishes for
// these contacts (the note says which).
struct ModelQuantity {
  std::string model;     // single_support, hybrid, error_transfer, ...
  std::string name;      // e.g. f1_over_f3
  std::string equation;  // thesis equation number, e.g. "3.34"
  std::optional<double> value;
  std::string unit;
  std::string description;
};

struct PushSupportPrediction {
  std::vector<ModelQuantity> quantities;
  std::vector<std::string> notes;
  // Looks a quantity up by model and name (nullptr if absent).
  const ModelQuantity* find(const std::string& model,
                            const std::string& name) const;
};

PushSupportPrediction predict_push_support(const PushSupportInput& input);

// The hybrid model's direction law (Eq. 3.49) as A cos(alpha - phi):
// A = S_p / |C1 C2| (deg), phi = 0 (alpha is measured from x_1).
struct DirectionPrediction {
  double amplitude_deg = 0;
  double phase_deg = 0;
  double contact_distance_mm = 0;
};
DirectionPrediction hybrid_direction_law(const PushSupportInput& input,
                                         double distance_mm);

// Reads and validates a model YAML (keys in model_yaml_help()). Throws
// InputError naming the file and key: missing, wrong type, out of range,
// unknown.
PushSupportInput read_push_support_input(const std::string& path);

// The YAML format, for --help.
const char* model_yaml_help();

}  // namespace pushlab
