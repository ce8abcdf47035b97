// A linear joint-space attractor, xi_dot = -gain (xi - target), as a BM model: one Gaussian
// whose dynamics are A^1 = -gain I, B^1 = 0, with D the whole space. The controller steps it
// through the runtime like any generated model, so tests and tools that must not depend on a
// trained model still run the shipped code path. A value type: it carries its own arrays, and
// copies point to their own.
#pragma once

#include "bmds/runtime/model_view.hpp"

namespace bmds::fw {

template <int N>
class LinearAttractorModel : public ModelView<double, N, 1> {
 public:
  using View = ModelView<double, N, 1>;

  /// Holds still at the origin (gain 0) until assigned. Real-time safe: yes.
  LinearAttractorModel() noexcept : View{} { point_to_data(); }
  /// Real-time safe: yes.
  LinearAttractorModel(const double* target_rad, double gain_per_s) noexcept : View{} {
    for (int i = 0; i < N; ++i) {
      data_.target[i] = target_rad[i];
      data_.inv_chol[i * N + i] = 1.0;
      data_.a[i * N + i] = -gain_per_s;
    }
    data_.normal[0] = 1.0;
    data_.log_norm[0] = -0.5 * N * 1.8378770664093453;  // log N's normalizer: -d/2 log(2 pi)
    point_to_data();
  }
  LinearAttractorModel(const LinearAttractorModel& other) noexcept : View{}, data_(other.data_) {
    point_to_data();
  }
  LinearAttractorModel& operator=(const LinearAttractorModel& other) noexcept {
    data_ = other.data_;
    point_to_data();
    return *this;
  }
  ~LinearAttractorModel() = default;

  double target_rad(int joint) const noexcept { return data_.target[joint]; }

 private:
  struct Data {
    double target[N] = {}, mu[N] = {}, inv_chol[N * N] = {}, log_norm[1] = {}, a[N * N] = {},
           b[N] = {}, normal[N] = {}, plane_slope[1] = {};
    int parent[1] = {-1}, first_child[1] = {-1}, next_sibling[1] = {-1};  // G^1 alone
  };

  void point_to_data() noexcept {
    View& view = *this;
    view = View{N,
                1,
                data_.target,
                data_.mu,
                data_.inv_chol,
                data_.log_norm,
                data_.a,
                data_.b,
                data_.normal,
                -1e300,  // D: everywhere
                data_.parent,
                data_.first_child,
                data_.next_sibling,
                FieldForm::kPaper,
                0.0,
                data_.plane_slope,
                0.0,
                nullptr,
                0.0,
                0.0};
  }

  Data data_;
};

}  // namespace bmds::fw
