// The columns of a simulation's samples, per model: their names (the CSV header of
// `hrimpact simulate --output`) and the Sample member each holds, in order. One table
// for every front-end that lays samples out by name (the CLI's CSV, Python's arrays).
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string_view>

#include "hrimpact/core/params.hpp"
#include "hrimpact/core/simulate.hpp"

namespace hrimpact {

/// One column: a real value (`value`) or a mode (`mode`, an integer); the other is null.
struct SampleColumn {
  std::string_view name;
  double Sample::*value = nullptr;
  int Sample::*mode = nullptr;
};

namespace detail {
using S = Sample;
inline constexpr SampleColumn kPmlaColumns[] = {
    {"t", &S::t},       {"s", &S::s},      {"force", &S::force},
    {"x", &S::x},       {"phi", &S::phi1}, {"omega", &S::omega1},
    {"disp", &S::disp}, {"vel", &S::vel},  {"mode", nullptr, &S::mode1}};
inline constexpr SampleColumn kHumanColumns[] = {{"t", &S::t},
                                                 {"s", &S::s},
                                                 {"force", &S::force},
                                                 {"x", &S::x},
                                                 {"phi1", &S::phi1},
                                                 {"omega1", &S::omega1},
                                                 {"phi2", &S::phi2},
                                                 {"omega2", &S::omega2},
                                                 {"disp", &S::disp},
                                                 {"vel", &S::vel},
                                                 {"mode1", nullptr, &S::mode1},
                                                 {"mode2", nullptr, &S::mode2}};

// The same columns with the robot's speed sdot right after s (the second column).
template <std::size_t N>
constexpr std::array<SampleColumn, N + 1> WithRobotSpeed(const SampleColumn (&columns)[N]) {
  std::array<SampleColumn, N + 1> out{};
  std::size_t j = 0;
  for (std::size_t i = 0; i < N; ++i) {
    out[j++] = columns[i];
    if (i == 1) out[j++] = {"sdot", &S::sdot};
  }
  return out;
}
inline constexpr auto kPmlaBodyColumns = WithRobotSpeed(kPmlaColumns);
inline constexpr auto kHumanBodyColumns = WithRobotSpeed(kHumanColumns);
}  // namespace detail

/// The model's columns: the PMLA's t, s, force, x, phi, omega, disp, vel, mode (its one
/// joint is phi1/omega1/mode1); the human's t, s, force, x, phi1, omega1, phi2, omega2,
/// disp, vel, mode1, mode2.
inline std::span<const SampleColumn> SampleColumns(ModelKind kind) {
  if (kind == ModelKind::kPmla) return detail::kPmlaColumns;
  return detail::kHumanColumns;
}

/// The columns of a robot with finite mass (docs/model.md §11): the model's, with the
/// robot's speed `sdot` [m/s] right after `s`; `robot_body` false: SampleColumns(kind).
inline std::span<const SampleColumn> SampleColumns(ModelKind kind, bool robot_body) {
  if (!robot_body) return SampleColumns(kind);
  if (kind == ModelKind::kPmla) return detail::kPmlaBodyColumns;
  return detail::kHumanBodyColumns;
}

}  // namespace hrimpact
