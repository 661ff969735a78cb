#pragma once
// The bridge to Simbody (private to the engine). Simbody 3.7's headers do not compile as C++20
// (GCC 12 finds its catch-all comparison templates ambiguous with C++20's rewritten operator==),
// so simbody_plant.cpp is compiled as C++17 and sees only this plain header; everything about the
// eye stays in C++20 code behind the callbacks.
#include <array>
#include <functional>
#include <memory>

namespace eyesim::detail {

struct PlantSetup {
  int num_eyes = 0;
  std::array<std::array<double, 3>, 2> centre{};   // globe centres in the head frame [m]
  std::array<double, 2> mass{}, radius{};           // [kg], [m]
  std::array<std::array<double, 9>, 2> R_start{};   // row-major R_OE at t = 0
  std::array<std::array<double, 6>, 2> a_start{};   // activations at t = 0
  // Net torque [N·m, head axes] on eye e for its orientation R (row-major), angular velocity w
  // [rad/s, head axes] and activations a.
  std::function<void(int e, const double* R, const double* w, const double* a, double* torque)> torque;
  // Activation rates ȧ for eye e at time t.
  std::function<void(double t, int e, const double* a, double* adot)> activation_rate;
  int integrator = 0;  // 0 RungeKuttaMerson, 1 SemiExplicitEuler2, 2 CPodes BDF
  double accuracy = 1e-5;
  double max_step = 2e-3;
};

class SimbodyPlant {
 public:
  explicit SimbodyPlant(PlantSetup setup);
  ~SimbodyPlant();
  bool advance_to(double t);  // false on integrator failure
  void input_changed();       // the excitation input changed: restart the integrator's history
  double time() const;
  int steps_taken() const;
  void read(int e, double* R, double* w, double* a) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace eyesim::detail
