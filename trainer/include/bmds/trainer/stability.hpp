// Sampled checks of Theorem 1's conditions on a candidate model (docs/interpretation.md).
// Everything is evaluated through the runtime's own functions over the packed view, so the
// checks certify the code that ships.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <string>
#include <vector>

#include "bmds/runtime/evaluate.hpp"
#include "bmds/trainer/check_set.hpp"
#include "bmds/trainer/convergence.hpp"
#include "bmds/trainer/density_table.hpp"
#include "bmds/trainer/mixture.hpp"
#include "bmds/trainer/parameters.hpp"
#include "bmds/trainer/training_report.hpp"

namespace bmds::trainer {

struct StabilityResult {
  long b_rim_points = 0;        ///< points of D's rim, where (b) is not required
  bool a_holds = false;         ///< (a) f(0) = 0: Omega^1 at the target, in D, blend ~ 0
  double a_residual = 0.0;      ///< |pair blend at 0| before the runtime's exact-zero rule
  ConditionCount b;             ///< (b) in every subregion, inside D
  double b_worst = 0.0;         ///< most negative value / scale among the (b) failures
  ConditionCount c;             ///< (c) v^k . f > 0 on the active part of Phi^k, Omega^k side
  ConditionCount c_other_side;  ///< the same with Omega^(k-1)'s dynamics (reported only)
  ConditionCount d2;            ///< (d2) sliding on the edge of D runs along the motion; kSmooth:
                                ///< (g), band points without local progress whose trajectory
                                ///< does not reach the target
  ConditionCount g_local;       ///< kSmooth: (g)'s local test on the band points
  long edge_points = 0;         ///< edge points that the Newton projection reached
  bool e_holds = false;         ///< (e) sym(A^1) negative definite
  double a1_max_sym_eig = 0.0;  ///< largest eigenvalue of sym(A^1)
  std::string first_failure;    ///< the first violation found, for messages
  /// The planes where (c) failed, by their Gaussian (0-based), and the points.
  std::vector<int> c_failed_planes;
  std::vector<Eigen::VectorXd> c_failures;

  /// Everything but (d) holds, allowing `b_budget` (b) failures (those of the initial model).
  bool core_passed(long b_budget = 0) const {
    return a_holds && e_holds && b.failed <= b_budget && c.failed == 0;
  }
};

/// Per check point: the nearest Gaussian (by its first sample, a stable identity) and whether
/// (b) failed there, so that a merge re-checks only the points its change can affect.
struct MeshVerdicts {
  std::vector<int> nearest_id;
  std::vector<unsigned char> zone;  ///< 0 outside D, 1 in D's rim, 2 in D's core
  std::vector<unsigned char> failed;
  long failed_count = 0;
};

/// The edge of D for (d2): the points, projected onto p = delta for the last model checked.
struct EdgeVerdicts {
  Eigen::MatrixXd points;  ///< d x E, target-centred
};

/// kSmooth: the band points where f makes no local progress, for the trajectories from them.
struct BandVerdicts {
  std::vector<Eigen::VectorXd> stalled;  ///< target-centred
};

/// What a merge changed: the Gaussians (0-based, in the new model, ascending) whose subregions
/// involve the merged one. Points whose nearest Gaussian is not among them, did not change, and
/// whose membership of D did not change keep their verdicts ("a merge's checks cover the
/// subregions it changes").
struct MergeScope {
  std::vector<int> gaussians;
  int merged = -1;  ///< the merged Gaussian (0-based); every other one is unchanged
  bool contains(int k) const { return std::binary_search(gaussians.begin(), gaussians.end(), k); }
};

class StabilityChecker {
 public:
  StabilityChecker(CheckSet set, const TrainParameters& params, double diag, double v_max);

  const CheckSet& check_set() const { return set_; }

  /// Threads the point loops of check_core() and check_band() run on (0: one per core); the
  /// results do not depend on it.
  void set_threads(int threads) { threads_ = threads; }

  /// Adds check points (d x n, target-centred): where a denser set found a (b) violation that
  /// this set missed, so later merges are checked there too. Verdicts computed before are stale.
  void add_points(const Eigen::MatrixXd& points);

  /// Adds plane points (target-centred): where a denser set found a (c) violation that this
  /// set missed. Every plane is then also checked at each of them, projected onto it.
  void add_plane_points(const std::vector<Eigen::VectorXd>& points);
  long added_plane_points() const { return static_cast<long>(plane_added_.size()); }

  /// The points of every plane where `model` violates (c).
  std::vector<Eigen::VectorXd> failing_plane_points(const Mixture& model) const;

  /// The check points where `model` violates (b).
  Eigen::MatrixXd failing_points(const Mixture& model);

  /// (a), (e), (b) on every check point and (c) on the hyperplanes of the Gaussians listed in
  /// `planes` (0-based; every plane when empty). With `stop_at_failure`, stops at the first
  /// failure of (a), (c), (e) or once (b) fails at more than `b_budget` points.
  /// With `previous` and `scope`, only the points the merge can affect are re-evaluated (the
  /// counts of `b` then cover those points, except `b.failed`, which is the total); `out`
  /// receives the verdicts of every point.
  StabilityResult check_core(const Mixture& model, const std::vector<int>& planes,
                             bool stop_at_failure, long b_budget = 0,
                             const MeshVerdicts* previous = nullptr,
                             const MergeScope* scope = nullptr, MeshVerdicts* out = nullptr);

  /// (d2) on the edge of D: Newton-projects every edge point (warm start) onto p = delta of
  /// `model` and checks the Filippov sliding velocity where f points out of D and A^1 xi points
  /// in. Always the whole edge: a merge moves D's edge far from the merged Gaussians too.
  void check_edge(const Mixture& model, EdgeVerdicts& edge, int newton_iterations,
                  StabilityResult& result) const;

  /// check_edge, and for a smooth field the trajectories from the band points without local
  /// progress: (g) holds at a point when f progresses there or its trajectory converges.
  void check_edge_or_band(const Mixture& model, EdgeVerdicts& edge, int newton_iterations,
                          const IntegrationSettings& integration, StabilityResult& result) const;

  /// Starting points for the edge: the check points nearest to p = delta of `model`.
  EdgeVerdicts edge_seeds(const Mixture& model, int count);

  /// kSmooth: `count` points sampled in the band below D's edge (log delta - w < log p <
  /// log delta), radially around every Gaussian.
  EdgeVerdicts band_points(const Mixture& model, int count) const;

  /// (g) on the band (kSmooth), counted in `result.g_local`: f moves along the chain, towards
  /// the target or into D; the points where it does neither go to `stalled`, and
  /// verify_band() decides them by their trajectories.
  void check_band(const Mixture& model, const EdgeVerdicts& band, StabilityResult& result,
                  BandVerdicts* stalled = nullptr) const;

 private:
  void check_planes(const Mixture& model, const std::vector<int>& planes, bool stop_at_failure,
                    StabilityResult& result) const;
  bool check_plane_point(const Mixture& model, int k, const Eigen::VectorXd& x,
                         std::vector<double>& log_n, StabilityResult& result) const;

  CheckSet set_;
  std::vector<Eigen::VectorXd> plane_added_;
  DensityTable table_;
  const TrainParameters& params_;
  double diag_;
  double v_max_;
  int threads_ = 0;
};

/// The direction "along the motion" in subregion `region` (0-based) at x: towards the target
/// in Omega^1, v^K in Omega^K, from mu_x^(k+1) to mu_x^k in between.
model::PackedState motion_direction(const Mixture& model, Subregion region,
                                    const model::PackedState& x);

}  // namespace bmds::trainer
