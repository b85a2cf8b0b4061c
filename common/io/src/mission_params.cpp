#include "aquafel/io/mission_params.hpp"

#include "aquafel/core/model_encoding.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace aquafel::io {
namespace {
using T = ParamType;

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
std::string sw(bool b) { return b ? "1" : "0"; }

// Accessors: a setter receives cells for km units; a getter gives the value as written.
#define AQ_NUMBER(field) \
  [](MissionConfig& m, const ParamValue& v) { m.field = v.x; }, [](const MissionConfig& m, double) { return num(m.field); }
#define AQ_KM(field)                                                 \
  [](MissionConfig& m, const ParamValue& v) { m.field = v.x; },     \
      [](const MissionConfig& m, double km) { return num(m.field / km); }
#define AQ_SWITCH(field) \
  [](MissionConfig& m, const ParamValue& v) { m.field = v.x != 0; }, [](const MissionConfig& m, double) { return sw(m.field); }

const std::vector<MissionParam>& table() {
  static const std::vector<MissionParam> t = {
      // --- sampling and motion
      {"lambda", "mission", T::kNumber, "", 1e-3, 100.0, {},
       "sample spacing = lambda x GP length scale (Eq. s)", AQ_NUMBER(lambda)},
      {"vmax", "mission", T::kNumber, "cells/iteration", 1e-3, 100.0, {},
       "PSO velocity clamp per axis", AQ_NUMBER(vmax)},
      {"inertia", "mission", T::kNumber, "", 0.0, 10.0, {}, "inertia w of Eq. egpsovel", AQ_NUMBER(inertia)},
      {"c4", "mission", T::kNumber, "", 0.0, 100.0, {},
       "AquaFeL exploitation coefficient c4 (towards the zone's max mean)", AQ_NUMBER(exploit.c4)},
      {"zone_map_after_peak", "mission", T::kSwitch, "", 0, 1, {},
       "AquaFeL: a sub-swarm maps its zone (exploration c1-c3, exploitation c4) once a sample lies at its peak",
       AQ_SWITCH(zone_map_after_peak)},
      {"spare_vehicles_explore", "mission", T::kSwitch, "", 0, 1, {},
       "AquaFeL: with fewer zones than vehicles, one vehicle per zone and the others go on exploring",
       AQ_SWITCH(spare_vehicles_explore)},
      {"seek_memory_weight", "mission", T::kNumber, "", 0.0, 1.0, {},
       "AquaFeL: until a zone sample lies at the zone's estimated peak, its c1 and c2 are scaled by this (1: the authors')",
       AQ_NUMBER(seek_memory_weight)},
      {"peak_pin_radius", "mission", T::kNumber, "cells", 0.0, 1000.0, {},
       "distance from the zone's estimated peak within which a sample pins it", AQ_NUMBER(peak_pin_radius)},
      {"check_interval_km", "mission", T::kNumber, "km", 0.0, 1000.0, {},
       "phase checks every this much mean fleet travel (0: every iteration)", AQ_KM(check_interval)},
      {"stuck_leader_stop", "mission", T::kSwitch, "", 0, 1, {},
       "a check interval ends when the leading vehicle did not move", AQ_SWITCH(stuck_leader_stop)},
      {"clip_to_budget", "mission", T::kSwitch, "", 0, 1, {},
       "vehicles stop exactly at their distance budget", AQ_SWITCH(clip_to_budget)},
      {"keep_off_land", "mission", T::kSwitch, "", 0, 1, {},
       "no straight step crosses land: a step that would cross it goes round (0: the authors' motion)",
       AQ_SWITCH(keep_off_land)},
      {"route_round_islands", "mission", T::kSwitch, "", 0, 1, {},
       "a swarm pull across an island is followed round it (0: the vehicle stays on the near shore)",
       AQ_SWITCH(route_round_islands)},
      {"projection", "mission", T::kChoice, "", 0, 0, {"row_shift", "nearest_safe"},
       "how a position on land is put back into the safe water",
       [](MissionConfig& m, const ParamValue& v) {
         m.projection.mode = v.text == "row_shift" ? ProjectionMode::kRowShift : ProjectionMode::kNearestSafe;
       },
       [](const MissionConfig& m, double) {
         return std::string(m.projection.mode == ProjectionMode::kRowShift ? "row_shift" : "nearest_safe");
       }},
      {"projection_margin", "mission", T::kInteger, "cells", 0, 50, {},
       "width of the unsafe band along the shore",
       [](MissionConfig& m, const ParamValue& v) { m.projection.margin = int(v.x); },
       [](const MissionConfig& m, double) { return std::to_string(m.projection.margin); }},
      {"max_iterations", "mission", T::kInteger, "iterations", 1, 1e7, {},
       "safety cap: the mission ends after this many PSO iterations",
       [](MissionConfig& m, const ParamValue& v) { m.max_iterations = int(v.x); },
       [](const MissionConfig& m, double) { return std::to_string(m.max_iterations); }},
      {"fleet_stream", "mission", T::kSwitch, "", 0, 1, {},
       "one fleet random stream (the authors' Python MT19937) instead of one per vehicle", AQ_SWITCH(fleet_stream)},
      // --- targets and zones
      {"targets_in_safe_area", "mission", T::kSwitch, "", 0, 1, {},
       "swarm targets (max mean, max uncertainty) only among reachable safe cells", AQ_SWITCH(targets_in_safe_area)},
      {"spread_uncertainty_targets", "mission", T::kSwitch, "", 0, 1, {},
       "each vehicle its own uncertainty target, at least target_separation apart",
       AQ_SWITCH(spread_uncertainty_targets)},
      {"target_separation", "mission", T::kNumber, "cells", 0.0, 10000.0, {},
       "least distance between spread uncertainty targets", AQ_NUMBER(target_separation)},
      {"spare_target_travel_cost", "mission", T::kNumber, "", 0.0, 100.0, {},
       "spare vehicles' targets by std - cost x top std x distance / map diagonal (0: highest std)",
       AQ_NUMBER(spare_target_travel_cost)},
      {"spare_target_commit", "mission", T::kNumber, "", 0.0, 1.0, {},
       "a spare keeps its target until near it or its std < this x the highest (0: re-chosen every update)",
       AQ_NUMBER(spare_target_commit)},
      {"zone_threshold", "mission", T::kNumber, "", 0.0, 1.0, {},
       "action-zone centres: value >= this fraction of the maximum", AQ_NUMBER(zones.threshold_fraction)},
      {"zone_length_km", "mission", T::kNumber, "km", 1e-3, 1000.0, {},
       "the lake length of Eq. rad_action (zone radius = length / vehicles; default: the map's shorter side)",
       AQ_KM(zones.length_cells)},
      {"zone_memory", "mission", T::kSwitch, "", 0, 1, {},
       "personal bests restricted to the vehicle's zone after the phase switch", AQ_SWITCH(zone_memory)},
      {"zone_models_whole_lake", "mission", T::kSwitch, "", 0, 1, {},
       "zone nodes report their model on every water cell", AQ_SWITCH(zone_models_whole_lake)},
      {"fusion", "mission", T::kChoice, "", 0, 0, {"replace", "bcm", "rbcm"},
       "how the server merges the zone models",
       [](MissionConfig& m, const ParamValue& v) { parse_fusion_mode(v.text, &m.fusion); },
       [](const MissionConfig& m, double) { return std::string(to_string(m.fusion)); }},
      // --- the GP
      {"length_scale", "mission", T::kNumber, "cells", 1e-3, 10000.0, {},
       "initial GP length scale (ML-II starts here at every fit)", AQ_NUMBER(gp.length_scale)},
      {"length_scale_bounds", "mission", T::kPair, "cells", 1e-3, 10000.0, {},
       "ML-II bounds [min, max] of the length scale",
       [](MissionConfig& m, const ParamValue& v) {
         m.gp.length_scale_min = v.x;
         m.gp.length_scale_max = v.y;
       },
       [](const MissionConfig& m, double) {
         return "[" + num(m.gp.length_scale_min) + ", " + num(m.gp.length_scale_max) + "]";
       }},
      {"length_scale_max", "mission", T::kNumber, "cells", 1e-3, 10000.0, {},
       "upper ML-II bound of the length scale, also the initial length scale",
       [](MissionConfig& m, const ParamValue& v) { m.gp.length_scale_max = m.gp.length_scale = v.x; },
       [](const MissionConfig& m, double) { return num(m.gp.length_scale_max); }},
      {"noise", "mission", T::kNumber, "", 0.0, 1e3, {},
       "variance added to the GP's training diagonal (jitter / sensor noise)", AQ_NUMBER(gp.noise)},
      // --- model: the learners' backend
      {"backend", "model", T::kChoice, "", 0, 0, {"dense", "gmrf"},
       "the learners' model: dense exact GP, or sparse GMRF on CHOLMOD",
       [](MissionConfig& m, const ParamValue& v) { parse_gp_backend(v.text, &m.gp.backend); },
       [](const MissionConfig& m, double) { return std::string(to_string(m.gp.backend)); }},
      {"alpha", "model", T::kInteger, "", 2, 6, {}, "gmrf: SPDE exponent (Matern smoothness nu = alpha - 1)",
       [](MissionConfig& m, const ParamValue& v) { m.gp.gmrf_alpha = int(v.x); },
       [](const MissionConfig& m, double) { return std::to_string(m.gp.gmrf_alpha); }},
      {"mesh_spacing", "model", T::kInteger, "cells", 0, 1000, {},
       "gmrf: lattice spacing (0: the finest within max_nodes)",
       [](MissionConfig& m, const ParamValue& v) { m.gp.gmrf_mesh_spacing = int(v.x); },
       [](const MissionConfig& m, double) { return std::to_string(m.gp.gmrf_mesh_spacing); }},
      {"max_nodes", "model", T::kInteger, "", 100, 1e7, {}, "gmrf: node budget of the automatic spacing",
       [](MissionConfig& m, const ParamValue& v) { m.gp.gmrf_max_nodes = int(v.x); },
       [](const MissionConfig& m, double) { return std::to_string(m.gp.gmrf_max_nodes); }},
      {"extension", "model", T::kInteger, "cells", 0, 1000, {},
       "gmrf: the lattice extends this far beyond the shore (0: the shore is the boundary)",
       [](MissionConfig& m, const ParamValue& v) { m.gp.gmrf_extension = int(v.x); },
       [](const MissionConfig& m, double) { return std::to_string(m.gp.gmrf_extension); }},
      {"edge", "model", T::kChoice, "", 0, 0, {"absorbing", "neumann"},
       "gmrf: the lattice's outer edge: absorbing (the field decays beyond it) or neumann (zero flux)",
       [](MissionConfig& m, const ParamValue& v) {
         m.gp.gmrf_edge = v.text == "absorbing" ? GmrfEdge::kAbsorbing : GmrfEdge::kNeumann;
       },
       [](const MissionConfig& m, double) {
         return std::string(m.gp.gmrf_edge == GmrfEdge::kAbsorbing ? "absorbing" : "neumann");
       }},
      {"range_max", "model", T::kNumber, "cells", 0.0, 1e6, {},
       "gmrf: upper ML-II bound of the range (0: 4 x length_scale_max)", AQ_NUMBER(gp.gmrf_range_max)},
      {"refit_growth", "model", T::kNumber, "", 0.0, 100.0, {},
       "gmrf: refit the hyper-parameters when the samples grew by this factor (0: every fit)",
       AQ_NUMBER(gp.gmrf_refit_growth)},
      {"drift", "model", T::kChoice, "", 0, 0, {"none", "estimate"},
       "moving pollution: the learners estimate the field's drift and learn each sample where it has drifted to (dense only)",
       [](MissionConfig& m, const ParamValue& v) { m.gp.drift_estimate = v.text == "estimate"; },
       [](const MissionConfig& m, double) { return std::string(m.gp.drift_estimate ? "estimate" : "none"); }},
      {"index", "model", T::kChoice, "", 0, 0, {"mean", "worst"},
       "several water parameters: the swarm steers by their weighted mean (mean) or by the worst of them (worst)",
       [](MissionConfig& m, const ParamValue& v) {
         m.gp.index_rule = v.text == "worst" ? IndexRule::kWorst : IndexRule::kWeightedMean;
       },
       [](const MissionConfig& m, double) { return std::string(to_string(m.gp.index_rule)); }},
      {"drift_max", "model", T::kNumber, "", 1e-4, 1.0, {},
       "drift: largest drift searched, in cells per cell a boat travels (current speed / boat speed)",
       AQ_NUMBER(gp.drift_max)},
      // --- the zone models on the wire (issue 10)
      {"model_encoding", "mission", T::kChoice, "", 0, 0,
       {"f32", "f16", "q8", "q8-delta", "p8-delta", "f64", "f32+deflate", "f16+deflate", "q8+deflate",
        "q8-delta+deflate", "p8-delta+deflate", "f64+deflate"},
       "zone models on the wire (docs/benchmarks.md, Compact zone models)",
       [](MissionConfig& m, const ParamValue& v) { parse_model_coding(v.text, &m.model_coding); },
       [](const MissionConfig& m, double) { return to_string(m.model_coding); }},
      // --- deprecated spellings (the old --set keys), kept as aliases
      {"gmrf_alpha", "model", T::kInteger, "", 2, 6, {}, "",
       [](MissionConfig& m, const ParamValue& v) { m.gp.gmrf_alpha = int(v.x); },
       [](const MissionConfig& m, double) { return std::to_string(m.gp.gmrf_alpha); }, "alpha"},
      {"gmrf_range_max", "model", T::kNumber, "cells", 0.0, 1e6, {}, "", AQ_NUMBER(gp.gmrf_range_max), "range_max"},
      {"safe_targets", "mission", T::kSwitch, "", 0, 1, {}, "", AQ_SWITCH(targets_in_safe_area),
       "targets_in_safe_area"},
      {"spread_targets", "mission", T::kSwitch, "", 0, 1, {}, "", AQ_SWITCH(spread_uncertainty_targets),
       "spread_uncertainty_targets"},
      {"margin", "mission", T::kInteger, "cells", 0, 50, {}, "",
       [](MissionConfig& m, const ParamValue& v) { m.projection.margin = int(v.x); },
       [](const MissionConfig& m, double) { return std::to_string(m.projection.margin); }, "projection_margin"},
      {"check_interval", "mission", T::kNumber, "cells", 0.0, 10000.0, {}, "", AQ_NUMBER(check_interval),
       "check_interval_km"},
  };
  return t;
}
#undef AQ_NUMBER
#undef AQ_KM
#undef AQ_SWITCH

const char* type_name(ParamType t) {
  switch (t) {
    case T::kNumber: return "number";
    case T::kInteger: return "integer";
    case T::kSwitch: return "switch";
    case T::kChoice: return "choice";
    case T::kPair: return "pair";
  }
  return "?";
}

std::string range_text(const MissionParam& p) {
  if (p.type == T::kSwitch) return "0 or 1";
  if (p.type == T::kChoice) {
    std::string s;
    for (const auto& c : p.choices) s += (s.empty() ? "" : " | ") + c;
    return s;
  }
  return "[" + num(p.min) + ", " + num(p.max) + "]";
}

/// "targets_in_safe_area", or "check_interval_km (in km, not cells)" when the units differ.
std::string alias_target(const MissionParam& alias) {
  const MissionParam* to = nullptr;
  for (const auto& p : table())
    if (std::string(p.name) == alias.replaced_by) to = &p;
  std::string s = alias.replaced_by;
  if (to && std::string(to->unit) != alias.unit) s += std::string(" (in ") + to->unit + ", not " + alias.unit + ")";
  return s;
}

bool number(const std::string& s, double* out) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  if (b == std::string::npos) return false;
  const std::string t = s.substr(b, e - b + 1);
  char* end = nullptr;
  *out = std::strtod(t.c_str(), &end);
  return *end == '\0' && std::isfinite(*out);
}
}  // namespace

const std::vector<MissionParam>& mission_params() { return table(); }

const MissionParam* find_mission_param(const std::string& name) {
  for (const auto& p : table())
    if (name == p.name) return &p;
  return nullptr;
}

std::string parse_param_value(const MissionParam& p, const std::string& text, double km, ParamValue* out,
                              const std::string& shown_name) {
  const std::string unit = *p.unit ? std::string(" ") + p.unit : "";
  auto bad = [&](const std::string& expected) {
    return "'" + (shown_name.empty() ? std::string(p.name) : shown_name) + "' must be " + expected + ", not '" +
           text + "'";
  };
  ParamValue v;
  v.text = text;
  const double scale = std::string(p.unit) == "km" ? km : 1.0;
  auto in_range = [&](double x) { return x >= p.min && x <= p.max; };
  switch (p.type) {
    case T::kChoice:
      for (const auto& c : p.choices)
        if (c == text) {
          *out = v;
          return "";
        }
      return bad("one of " + range_text(p));
    case T::kSwitch:
      if (text == "1" || text == "true" || text == "yes" || text == "on") v.x = 1;
      else if (text == "0" || text == "false" || text == "no" || text == "off") v.x = 0;
      else return bad("0 or 1 (true or false)");
      *out = v;
      return "";
    case T::kPair: {
      std::string s = text;
      if (s.size() >= 2 && s.front() == '[' && s.back() == ']') s = s.substr(1, s.size() - 2);
      const auto comma = s.find(',');
      if (comma == std::string::npos || !number(s.substr(0, comma), &v.x) || !number(s.substr(comma + 1), &v.y) ||
          !in_range(v.x) || !in_range(v.y) || !(v.x <= v.y))
        return bad("a pair [min, max] with min <= max, both in " + range_text(p) + unit);
      v.x *= scale;
      v.y *= scale;
      *out = v;
      return "";
    }
    case T::kNumber:
    case T::kInteger: {
      const bool integer = p.type == T::kInteger;
      const std::string expected = (integer ? "an integer in " : "a finite number in ") + range_text(p) + unit;
      if (!number(text, &v.x) || (integer && v.x != std::floor(v.x)) || !in_range(v.x)) return bad(expected);
      v.x *= scale;
      *out = v;
      return "";
    }
  }
  return bad("known");
}

std::string set_mission_param(MissionConfig& m, const std::string& key, const std::string& text, double km,
                              std::string* warning, const char* section) {
  const MissionParam* p = find_mission_param(key);
  const std::string shown = section ? std::string(section) + "." + key : key;
  if (!p || (section && std::string(section) != p->section))
    return section ? "unknown key '" + key + "' in " + section + " (allowed: " + mission_param_names(section) + ")"
                   : "unknown parameter '" + key + "' (known: " + mission_param_names() + ")";
  ParamValue v;
  const std::string problem = parse_param_value(*p, text, km, &v, shown);
  if (!problem.empty()) return problem;
  p->set(m, v);
  if (p->replaced_by && warning) *warning = "'" + shown + "' is deprecated: use '" + alias_target(*p) + "'";
  return "";
}

std::string mission_param_names(const char* section) {
  std::string s;
  for (const auto& p : table())
    if (!p.replaced_by && (!section || std::string(section) == p.section)) s += (s.empty() ? "" : ", ") + std::string(p.name);
  return s;
}

std::string mission_params_help() {
  std::string s;
  for (const auto& p : table()) {
    if (p.replaced_by) continue;
    s += std::string("  ") + p.name + " (" + (*p.unit ? std::string(p.unit) + ", " : "") + range_text(p) + "): " +
         p.doc + "\n";
  }
  std::string aliases;
  for (const auto& p : table())
    if (p.replaced_by) aliases += (aliases.empty() ? "" : "; ") + std::string(p.name) + " -> " + alias_target(p);
  return s + "  deprecated, still accepted: " + aliases + "\n";
}

std::string mission_params_markdown() {
  const double km = cells_per_km(100.0);
  const MissionConfig r = make_mission(Planner::kAquafelFederated, Profile::kReference, 4, 100.0);
  const MissionConfig pa = make_mission(Planner::kAquafelFederated, Profile::kPaper, 4, 100.0);
  const MissionConfig im = make_mission(Planner::kAquafelFederated, Profile::kImproved, 4, 100.0);
  std::string s =
      "| key (scenario section) | type | unit | range | `reference` | `paper` | `improved` | meaning |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : table()) {
    if (p.replaced_by) continue;
    std::string range = range_text(p);
    for (auto at = range.find('|'); at != std::string::npos; at = range.find('|', at + 2)) range.replace(at, 1, "\\|");
    s += std::string("| `") + p.name + "` (" + p.section + ") | " + type_name(p.type) + " | " + p.unit + " | " +
         range + " | " + p.get(r, km) + " | " + p.get(pa, km) + " | " + p.get(im, km) + " | " + p.doc +
         " |\n";
  }
  std::string aliases;
  for (const auto& p : table())
    if (p.replaced_by) {
      std::string to = alias_target(p);
      const auto space = to.find(' ');
      to = space == std::string::npos ? "`" + to + "`" : "`" + to.substr(0, space) + "`" + to.substr(space);
      aliases += (aliases.empty() ? "" : "; ") + ("`" + std::string(p.name) + "` → ") + to;
    }
  return s + "\nDeprecated spellings, accepted with a warning: " + aliases + ".\n";
}

}  // namespace aquafel::io
