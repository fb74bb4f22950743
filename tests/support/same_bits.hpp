// Bit-for-bit comparison of simulation results, field by field: a memcmp of the structs
// would also compare their padding and the storage of an empty std::optional, which hold
// whatever was there. NaN equals NaN of the same bits; -0 differs from +0.
#pragma once

#include <bit>
#include <cstdint>
#include <optional>
#include <string>

#include "hrimpact/core/simulate.hpp"

namespace hrimpact::testing {

inline bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
inline bool SameBits(const std::optional<double>& a, const std::optional<double>& b) {
  return a.has_value() == b.has_value() && (!a || SameBits(*a, *b));
}

/// The name of the first metric in which a and b differ bitwise; empty when none does.
inline std::string MetricsDiffer(const Metrics& a, const Metrics& b) {
  struct Field {
    const char* name;
    double Metrics::*value;
  };
  static constexpr Field kValues[] = {{"v_init", &Metrics::v_init},
                                      {"t_imp", &Metrics::t_imp},
                                      {"peak_force", &Metrics::peak_force},
                                      {"t_peak_force", &Metrics::t_peak_force},
                                      {"peak_vel", &Metrics::peak_vel},
                                      {"t_peak_vel", &Metrics::t_peak_vel},
                                      {"max_disp", &Metrics::max_disp},
                                      {"t_max_disp", &Metrics::t_max_disp},
                                      {"final_force", &Metrics::final_force},
                                      {"final_disp", &Metrics::final_disp},
                                      {"final_force_rate", &Metrics::final_force_rate},
                                      {"max_rotation", &Metrics::max_rotation},
                                      {"stop_depth", &Metrics::stop_depth},
                                      {"robot_mass", &Metrics::robot_mass},
                                      {"reached_depth", &Metrics::reached_depth},
                                      {"robot_speed_at_peak", &Metrics::robot_speed_at_peak},
                                      {"work_robot", &Metrics::work_robot},
                                      {"kinetic", &Metrics::kinetic},
                                      {"dissipated_damper", &Metrics::dissipated_damper},
                                      {"dissipated_friction", &Metrics::dissipated_friction},
                                      {"work_contact", &Metrics::work_contact},
                                      {"work_controller", &Metrics::work_controller},
                                      {"robot_kinetic", &Metrics::robot_kinetic}};
  for (const Field& f : kValues)
    if (!SameBits(a.*f.value, b.*f.value)) return f.name;
  if (!SameBits(a.t_detect, b.t_detect)) return "t_detect";
  if (!SameBits(a.t_react, b.t_react)) return "t_react";
  if (!SameBits(a.t_stop, b.t_stop)) return "t_stop";
  if (a.switches != b.switches) return "switches";
  if (a.steps != b.steps) return "steps";
  if (a.rhs_evals != b.rhs_evals) return "rhs_evals";
  return {};
}

}  // namespace hrimpact::testing
