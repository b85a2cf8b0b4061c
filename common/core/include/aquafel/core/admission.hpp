#pragma once
/// Admission of what arrives from other roles: may its writer speak for the id it carries
/// (identity binding), and is a sample plausible (range, duplicates, speed). Pure core: the DDS
/// edge only reports which authenticated identity wrote a message (its partition); what counts
/// is decided here, and every refusal is counted by reason.
#include <cstdint>
#include <map>
#include <string>
#include <tuple>

#include "aquafel/core/protocol.hpp"

namespace aquafel {

/// Who wrote a message, as the transport can vouch for it.
struct Origin {
  enum class Kind : std::uint8_t {
    kUnchecked,  ///< the transport authenticates nobody (in-memory bus, DDS without security)
    kKnown,      ///< authenticated, and DDS access control let it write for `who` only
    kUnknown,    ///< authenticated transport, but no identity known for the writer
  };
  Kind kind = Kind::kUnchecked;
  Address who;
};

/// Reason keys of refused messages and samples (the report's "rejections").
namespace reason {
inline constexpr const char* kIdentityMismatch = "identity_mismatch";  ///< writer may not speak for that id
inline constexpr const char* kUnknownWriter = "unknown_writer";        ///< no identity for the writer
inline constexpr const char* kUnknownVehicle = "unknown_vehicle";
inline constexpr const char* kNonFinite = "non_finite";
inline constexpr const char* kWrongValues = "wrong_value_count";       ///< not one value per water parameter
inline constexpr const char* kOffLake = "off_lake";
inline constexpr const char* kOutOfRange = "out_of_range";             ///< outside scenario sensor.range
inline constexpr const char* kTooFast = "too_fast";                    ///< position jump beyond the vehicle's speed
inline constexpr const char* kNotMember = "not_in_zone";
inline constexpr const char* kBeforePlan = "before_zone_plan";
}  // namespace reason

/// Counts per reason key.
using Rejections = std::map<std::string, long>;
void merge_into(Rejections& into, const Rejections& from);

/// Why `m` may not count coming from `origin` ("" = it may): a vehicle speaks only for itself
/// (its samples, states, hellos), zone node k only for zone k (its guidance, fit reports, model,
/// acks), and the server for the mission (commands, welcome, zone plan, exploration data) and
/// for any zone it hosts. Unchecked origins always pass.
std::string check_origin(const Message& m, const Origin& origin);

/// Sample plausibility beyond check_sample(): the scenario's sensor range and a position jump
/// no faster than the vehicle can move. Keeps the last accepted sample per (vehicle, boot).
struct PlausibilityConfig {
  bool has_range = false;
  double range_lo = 0.0, range_hi = 0.0;
  /// Largest move per tick (cells): the PSO velocity clamp per axis (diagonal) or a lawnmower step.
  double max_step_cells = 0.0;  ///< <= 0: no speed check
  /// Allowed on top of the speed (cells): projection to the safe area, the shifted first sample.
  double slack_cells = 3.0;
};
PlausibilityConfig plausibility_of(const MissionConfig& m);

class SampleScreen {
 public:
  explicit SampleScreen(PlausibilityConfig c = {}) : c_(c) {}
  /// {reason key, explanation}; {"", ""} when plausible. Does not record the sample.
  std::pair<std::string, std::string> check(const Sample& s) const;
  /// Records an accepted sample (the reference of the next speed check of its vehicle).
  void accept(const Sample& s);

 private:
  PlausibilityConfig c_;
  std::map<std::pair<int, std::uint32_t>, Sample> last_;
};

}  // namespace aquafel
