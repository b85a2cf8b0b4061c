#pragma once
/// The zone-node role (federated learning): learns its action zone's model from the exploration
/// data plus its vehicles' samples, guides its sub-swarm, and reports its model to the server.
#include <memory>
#include <vector>

#include "aquafel/core/admission.hpp"
#include "aquafel/core/learner.hpp"
#include "aquafel/core/messages.hpp"

namespace aquafel {

class ZoneNode {
 public:
  ZoneNode(const LakeMap& map, const MissionConfig& config, int zone);

  int zone() const { return zone_; }
  bool has_plan() const { return learner_ != nullptr; }
  /// Exploration samples (all vehicles) before the plan: kept as the zone model's prior data.
  /// Invalid samples (check_sample) are refused and counted, as the server does.
  bool on_exploration_sample(const Sample& s);
  int rejected_samples() const { return rejected_; }
  const std::string& last_rejection() const { return last_rejection_; }
  /// Refused samples by reason key.
  const Rejections& rejections() const { return rejections_; }
  /// The plan: zone cells, members, initial targets (zone centre, global max uncertainty).
  void on_plan(const ZonePlan& plan);
  const std::vector<int>& members() const { return members_; }
  bool is_member(int vehicle) const;

  /// A sample of one of this zone's vehicles: add and refit. Returns false (and ignores it) for a
  /// vehicle outside the zone.
  bool on_sample(const Sample& s);
  /// After the samples of one sampling event: new maxima, new guidance; the fit report.
  FitReport end_sampling_event();
  /// Members' states after an iteration: updates the sub-swarm best.
  void on_states(const std::vector<VehicleState>& states);

  const Guidance& guidance() const { return guidance_; }
  /// The zone model on the zone's cells, or every water cell when whole_lake, encoded (and
  /// decoded) with MissionConfig::model_coding: under q8-delta its values are the differences
  /// from the exploration model (ZoneModel::relative).
  ZoneModel model(bool whole_lake);
  int num_fits() const { return learner_ ? learner_->num_fits() : 0; }
  const Learner* learner() const { return learner_.get(); }
  /// Zone samples accepted so far (each one fitted).
  std::int64_t accepted() const { return accepted_; }
  int num_samples() const { return learner_ ? learner_->num_samples() : 0; }

 private:
  const LakeMap* map_;
  MissionConfig config_;
  int zone_;
  std::int64_t accepted_ = 0;
  std::vector<Sample> prior_;
  /// q8-delta's reference: exploration_model(prior_) on every water cell, for reference_of_ samples.
  std::vector<std::vector<double>> reference_mean_, reference_sd_;  ///< per water parameter
  std::size_t reference_of_ = 0;
  bool has_reference_ = false;
  void encode(ZoneModel& z);
  std::unique_ptr<Learner> learner_;
  std::vector<int> cells_;
  std::vector<int> members_;
  std::vector<Vec2> zone_positions_;  ///< where the zone's accepted samples were taken
  Guidance guidance_;
  FitReport pending_;
  int rejected_ = 0;
  std::string last_rejection_;
  Rejections rejections_;
  SampleScreen screen_;
  bool refuse(const std::string& code, const std::string& why);
};

}  // namespace aquafel
