#pragma once
/// The six extraocular muscles of one eye, in a fixed order used by every per-muscle array.
#include <array>
#include <optional>
#include <string_view>

namespace eyesim {

enum class Muscle : int { LR = 0, MR = 1, SR = 2, IR = 3, SO = 4, IO = 5 };
inline constexpr int kNumMuscles = 6;

/// All muscles in index order, for range-for loops.
inline constexpr std::array<Muscle, kNumMuscles> kAllMuscles = {
    Muscle::LR, Muscle::MR, Muscle::SR, Muscle::IR, Muscle::SO, Muscle::IO};

/// Per-muscle data indexed by the enum (`values[Muscle::SO]`).
template <class T>
struct PerMuscle {
  std::array<T, kNumMuscles> values{};
  T& operator[](Muscle m) { return values[static_cast<int>(m)]; }
  const T& operator[](Muscle m) const { return values[static_cast<int>(m)]; }
  bool operator==(const PerMuscle&) const = default;
};

/// Abbreviation used in files, the CLI and reports: "LR", "MR", "SR", "IR", "SO", "IO".
constexpr std::string_view muscle_name(Muscle m) {
  constexpr std::array<std::string_view, kNumMuscles> names = {"LR", "MR", "SR", "IR", "SO", "IO"};
  return names[static_cast<int>(m)];
}

/// Clinical name, e.g. "lateral rectus".
constexpr std::string_view muscle_long_name(Muscle m) {
  constexpr std::array<std::string_view, kNumMuscles> names = {
      "lateral rectus", "medial rectus",    "superior rectus",
      "inferior rectus", "superior oblique", "inferior oblique"};
  return names[static_cast<int>(m)];
}

/// The muscle with abbreviation `name` (exact, upper case), or nullopt if there is none.
constexpr std::optional<Muscle> muscle_from_name(std::string_view name) {
  for (Muscle m : kAllMuscles)
    if (muscle_name(m) == name) return m;
  return std::nullopt;
}

/// Activations (dimensionless, 0 = relaxed, 1 = fully innervated), one per muscle.
using MuscleActivations = PerMuscle<double>;

}  // namespace eyesim
