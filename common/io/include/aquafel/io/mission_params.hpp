#pragma once
/// The mission parameters, each declared once (name, type, unit, range, one line of doc): the
/// scenario's `mission:` and `model:` keys, `aquafel-experiment --set KEY=VALUE`, its --help and
/// the table in docs/profiles.md all come from `mission_params()`.
///
/// To add a parameter: one entry in mission_params.cpp (and regenerate the docs table with
/// `aquafel-experiment --list-params`; a unit test compares them).
#include <algorithm>
#include <string>
#include <vector>

#include "aquafel/core/map.hpp"
#include "aquafel/core/mission.hpp"

namespace aquafel::io {

/// The km -> cells conversion of the whole project: cells per km for a map's cell size (m).
inline double cells_per_km(double cell_size_m) { return 1000.0 / cell_size_m; }
/// The lake length of the zone radius (Eq. rad_action) when `zone_length_km` is not given: the
/// map's shorter side (10 km for Ypacarai).
inline double default_zone_length_cells(const LakeMap& map) { return std::min(map.width(), map.height()); }

/// How a value is written. Switches: 0/1, true/false, yes/no, on/off. Pairs: [a, b] (YAML) or a,b.
enum class ParamType { kNumber, kInteger, kSwitch, kChoice, kPair };

/// A parsed value: numbers in x (and y for pairs), in cells when the unit is km; choices in text.
struct ParamValue {
  double x = 0.0, y = 0.0;
  std::string text;
};

struct MissionParam {
  const char* name;     ///< key in the scenario's `section:` and in --set
  const char* section;  ///< "mission" or "model"
  ParamType type;
  const char* unit;     ///< "km" (stored in cells), "cells", "cells/iteration", "" (none)
  double min, max;      ///< inclusive range of numbers (and of both members of a pair)
  std::vector<std::string> choices;  ///< kChoice: the accepted names
  const char* doc;      ///< one line
  void (*set)(MissionConfig&, const ParamValue&);
  /// The value in `m` as written (km for km units, at `cells_per_km`).
  std::string (*get)(const MissionConfig& m, double cells_per_km);
  /// Deprecated alias: the parameter to use instead (nullptr for a current name).
  const char* replaced_by = nullptr;
};

/// Every parameter, current names first in the order of the docs, then the deprecated aliases.
const std::vector<MissionParam>& mission_params();
/// The parameter called `name` (current or deprecated), or nullptr.
const MissionParam* find_mission_param(const std::string& name);

/// Parses `text` as a value of `p` (km converted with `cells_per_km`); "" or the problem, naming
/// the parameter (as `shown_name` when given), the expected type and range, and the value.
std::string parse_param_value(const MissionParam& p, const std::string& text, double cells_per_km,
                              ParamValue* out, const std::string& shown_name = "");

/// Sets `key` = `text` on `m`: "" or the problem (unknown key, bad value, out of range). A
/// deprecated alias works and puts its deprecation notice into `*warning` (when given).
/// With `section` ("mission", "model"), only that section's keys, shown as "section.key".
std::string set_mission_param(MissionConfig& m, const std::string& key, const std::string& text,
                              double cells_per_km, std::string* warning = nullptr,
                              const char* section = nullptr);

/// The current (not deprecated) names, comma-separated: for "allowed:" lists.
std::string mission_param_names(const char* section = nullptr);
/// One line per parameter for --help: "name (type, unit, range): doc".
std::string mission_params_help();
/// The Markdown table of docs/profiles.md (defaults of `reference`, `paper`, `improved` for the
/// federated AquaFeL planner with 4 vehicles on a 100 m grid), then the deprecated aliases.
std::string mission_params_markdown();

}  // namespace aquafel::io
