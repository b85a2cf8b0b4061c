#pragma once
/// Merging zone models into the final map (paper §"Federated/distributed Learning").
#include <string>
#include <vector>

#include "aquafel/core/model_encoding.hpp"
#include "aquafel/core/types.hpp"

namespace aquafel {

enum class FusionMode {
  /// Authors' code: the exploration model with each zone's cells replaced by that zone's model.
  kReplace,
  /// Product of experts with the exploration posterior as the shared prior (a Bayesian committee
  /// machine whose prior is the model every zone node started from): for each cell,
  /// 1/s^2 = 1/s0^2 + sum_k b_k (1/s_k^2 - 1/s0^2), m/s^2 = m0/s0^2 + sum_k b_k (m_k/s_k^2 -
  /// m0/s0^2), with b_k = 1. Valid when zone data sets are disjoint given the exploration data.
  /// An expert is skipped on cells where it is vaguer than the prior (1/s_k^2 <= 1/s0^2), which
  /// happens far from its data when its fitted length-scale is shorter.
  kBcm,
  /// Robust BCM weights b_k = min(1, max(0, 0.5 log(s0^2 / s_k^2))) (differential entropy).
  kRobustBcm,
};

/// One further water parameter's grids of a zone model (ZoneModel::extra).
struct ModelLayer {
  std::vector<double> mean, stddev;
  EncodedGrid mean_code, std_code;
};

/// One zone node's model: values on a subset of water cells.
struct ZoneModel {
  int zone = -1;
  std::vector<int> cells;  ///< water indices
  std::vector<double> mean, stddev;
  /// How the values travel (ZoneNode::model applies the encoding's loss; the DDS edge writes the
  /// codes). f64 with no codes: the values as they are.
  ModelCoding coding{ModelEncoding::kFloat64, false};
  /// The codes of mean and stddev (empty unless a zone node encoded them).
  EncodedGrid mean_code, std_code;
  /// q8-delta: mean / stddev are differences from the server's exploration model on `cells`;
  /// MissionServer::on_zone_model adds it and clears the flag.
  bool relative = false;
  /// Moving pollution (model.drift: estimate): the zone's drift estimated by its learner, cells
  /// per unit of mission clock (zone_drift); zero otherwise.
  Vec2 drift;
  double drift_gain = 0.0;  ///< the estimate's log-likelihood gain over no drift (its evidence)
  /// The drift estimated over all the zone node's samples (the exploration's and the zone's) when
  /// the model is made, its gain and its gains on the search grid (estimate_drift): the node's
  /// evidence for the lake's current, which the server fuses with the other nodes' (fuse_drift).
  Vec2 current;
  double current_gain = 0.0;
  std::vector<float> current_profile;
  double clock = 0.0;  ///< the mission clock the zone's learner describes (its newest sample's)
  /// Several water parameters: parameters 1..K-1 on the same cells, encoded the same way
  /// (mean / stddev above are parameter 0's).
  std::vector<ModelLayer> extra;
};

/// Parameter k's model of a zone: the zone model with parameter k's grids as its mean / stddev
/// (and no extra layers).
ZoneModel parameter_model(const ZoneModel& z, int k);

/// Fuses in place: `mean`/`stddev` hold the exploration model on all water cells on entry and
/// the final map on return. `variance_floor` guards divisions (the GP's noise term).
void fuse_models(FusionMode mode, const std::vector<ZoneModel>& zones, std::vector<double>& mean,
                 std::vector<double>& stddev, double variance_floor = 1e-12);

const char* to_string(FusionMode m);
bool parse_fusion_mode(const std::string& s, FusionMode* out);

}  // namespace aquafel
