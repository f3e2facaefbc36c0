#pragma once
// The machine key of a run summary's item, from its display label: what the CLI's JSON summary (`--summary`)
// and the Python package's `.summary` are keyed by, and what a sweep spec's `keep` names. The two front ends
// label their items alike and both key them here, so the same run gives the same keys in both.
//
// A key is derived from the label: each run of characters other than ASCII letters, digits and '_' becomes one
// '_', none at either end, the case kept (Omega and omega differ): "final alpha [rad]" -> final_alpha_rad,
// "t_end [s]" -> t_end_s. A label whose derived key would carry a formula or an equation number has its key
// here, the unit still in the name: "mu = omega/Omega" -> mu, "max |lambda|" -> abs_lambda_max.

#include <array>
#include <string>
#include <string_view>
#include <utility>

namespace gyro {

namespace detail {
/// Display labels whose derived key would be unreadable, and their keys.
inline constexpr std::array<std::pair<std::string_view, std::string_view>, 15> kSummaryKeys = {{
    {"mu = omega/Omega", "mu"},
    {"return time T = 2pi/(omega Phi0) [s]", "return_time_T_s"},
    {"max |Phi - its start value|", "max_abs_Phi_drift"},
    {"max |F/Omega - its start value|", "max_abs_F_over_Omega_drift"},
    {"max |lambda|", "abs_lambda_max"},
    {"criterion (4.1) (insufficient)", "criterion_41"},
    {"unstable points that (4.1) calls stable", "unstable_points_41_stable"},
    {"sleeping-top margin (C+C2)^2 w^2 - 4AR", "sleeping_top_margin"},
    {"max |heading error - speed error| [deg]", "max_abs_heading_minus_speed_error_deg"},
    {"max ||r| - 1|", "max_abs_r_norm_minus_1"},
    {"max |H.r|/|H|", "max_abs_H_dot_r_over_H"},
    {"pulsation period (6.6) at start [h]", "pulsation_period_at_start_h"},
    {"detection z = A^2 N/(4 sigma^2)", "detection_z"},
    {"detection threshold (false alarm 1e-3)", "detection_threshold"},
    {"node spacing T/2 [h]", "node_spacing_h"},
}};
}  // namespace detail

/// The machine key of the summary item labelled `label` (see the file comment).
inline std::string summary_key(std::string_view label) {
  for (const auto& [l, k] : detail::kSummaryKeys)
    if (l == label) return std::string(k);
  std::string key;
  bool gap = false;
  for (const char c : label) {
    const bool word = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!word) {
      gap = true;
      continue;
    }
    if (gap && !key.empty()) key += '_';
    gap = false;
    key += c;
  }
  return key;
}

}  // namespace gyro
