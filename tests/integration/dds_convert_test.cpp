// Core <-> IDL conversions: every round trip, the float32 model precision, malformed messages.
// No participants, no sockets.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include <zlib.h>

#include "aquafel/core/server.hpp"
#include "aquafel/core/zones.hpp"
#include "aquafel_idl/modelPubSubTypes.h"
#include "aquafel_idl/zonesPubSubTypes.h"
#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/topics.hpp"

namespace aquafel::dds {
namespace {

TEST(DdsConvert, VehicleStateRoundTrip) {
  VehicleState s;
  s.vehicle = 7;
  s.tick = 123456789012LL;
  s.position = {12.25, 99.5};
  s.velocity = {-3.0, 2.75};
  s.reading = 0.8125;
  s.distance = 154.0625;
  s.pbest = {11.0, 98.0};
  s.pbest_value = 0.9;
  s.done = true;
  s.zone = 3;
  s.unacked = 5;
  s.awaiting_learner = true;
  const VehicleState r = from_idl(to_idl(s));
  EXPECT_EQ(r.vehicle, s.vehicle);
  EXPECT_EQ(r.tick, s.tick);
  EXPECT_EQ(r.position, s.position);
  EXPECT_EQ(r.velocity, s.velocity);
  EXPECT_EQ(r.reading, s.reading);
  EXPECT_EQ(r.distance, s.distance);
  EXPECT_EQ(r.pbest, s.pbest);
  EXPECT_EQ(r.pbest_value, s.pbest_value);
  EXPECT_EQ(r.done, s.done);
  EXPECT_EQ(r.zone, s.zone);
  EXPECT_EQ(r.unacked, s.unacked);
  EXPECT_EQ(r.awaiting_learner, s.awaiting_learner);
}

TEST(DdsConvert, SampleRoundTripCarriesLearner) {
  Sample s;
  s.vehicle = 3;
  s.boot = 0xdeadbeefu;
  s.seq = 1ull << 40;
  s.tick = -5;
  s.position = {0.5, 1e-9};
  s.value = -1.25e-3;
  const aquafel_idl::Sample w = to_idl(s, 2);
  EXPECT_EQ(w.learner(), 2);
  const Sample r = from_idl(w);
  EXPECT_EQ(r.vehicle, s.vehicle);
  EXPECT_EQ(r.boot, s.boot);
  EXPECT_EQ(r.seq, s.seq);
  EXPECT_EQ(r.tick, s.tick);
  EXPECT_EQ(r.position, s.position);
  EXPECT_EQ(r.value, s.value);
  EXPECT_TRUE(r.extra.empty());
  EXPECT_EQ(to_idl(s, -1).learner(), -1);
  s.extra = {7.81, 3.25};  // several water parameters
  EXPECT_EQ(from_idl(to_idl(s, -1)).extra, s.extra);
}

TEST(DdsConvert, GuidanceRoundTrip) {
  Guidance g;
  g.swarm = 2;
  g.version = 99;
  g.coeff = {3.6845, 1.5614, 0.0, 3.1262};
  g.inertia = 0.7;
  g.gbest = {10, 20};
  g.max_uncertainty = {30.5, 40.5};
  g.max_mean = {50.25, 60.75};
  g.uncertainty_targets = {{1, 2}, {3, 4}, {5.5, 6.5}};
  const aquafel_idl::Guidance w = to_idl(g, 42);
  EXPECT_EQ(w.tick(), 42);
  const Guidance r = from_idl(w);
  EXPECT_EQ(r.swarm, g.swarm);
  EXPECT_EQ(r.version, g.version);
  EXPECT_EQ(r.coeff.c1, g.coeff.c1);
  EXPECT_EQ(r.coeff.c2, g.coeff.c2);
  EXPECT_EQ(r.coeff.c3, g.coeff.c3);
  EXPECT_EQ(r.coeff.c4, g.coeff.c4);
  EXPECT_EQ(r.inertia, g.inertia);
  EXPECT_EQ(r.gbest, g.gbest);
  EXPECT_EQ(r.max_uncertainty, g.max_uncertainty);
  EXPECT_EQ(r.max_mean, g.max_mean);
  ASSERT_EQ(r.uncertainty_targets.size(), g.uncertainty_targets.size());
  for (std::size_t i = 0; i < g.uncertainty_targets.size(); ++i) {
    EXPECT_EQ(r.uncertainty_targets[i], g.uncertainty_targets[i]);
  }
  Guidance empty;
  EXPECT_TRUE(from_idl(to_idl(empty)).uncertainty_targets.empty());
}

TEST(DdsConvert, FitReportRoundTripAndValidation) {
  FitReport f;
  f.learner = 1;
  f.vehicles = {0, 2, 5};
  f.length_scales = {3.5, 4.25, 10.0};
  f.fits = 3;
  const aquafel_idl::FitReport w = to_idl(f, 77);
  EXPECT_EQ(w.tick(), 77);
  const FitReport r = from_idl(w);
  EXPECT_EQ(r.learner, f.learner);
  EXPECT_EQ(r.vehicles, f.vehicles);
  EXPECT_EQ(r.length_scales, f.length_scales);
  EXPECT_EQ(r.fits, f.fits);
  aquafel_idl::FitReport bad = w;
  bad.length_scales().pop_back();
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
}

// A 30 x 20 lake with a dry column, and zones computed on a field with two peaks.
LakeMap plan_map() {
  std::vector<std::uint8_t> water(30 * 20, 1);
  for (int y = 0; y < 20; ++y) water[y * 30 + 15] = 0;
  return LakeMap(30, 20, water, 100.0, "square");
}

ZonePlan make_plan(const LakeMap& map) {
  std::vector<double> field(map.num_water());
  for (int i = 0; i < map.num_water(); ++i) {
    const auto& c = map.water_cells()[i];
    field[i] = std::exp(-0.02 * ((c.x - 5) * (c.x - 5) + (c.y - 5) * (c.y - 5))) +
               0.7 * std::exp(-0.02 * ((c.x - 24) * (c.x - 24) + (c.y - 14) * (c.y - 14)));
  }
  ZonePlan p;
  p.zones = compute_action_zones(map, field, 4, 6.0, 0.33);
  p.assignment = {0, 1, 0, 1, 0};
  p.global_max_uncertainty = {12.5, 33.5};
  return p;
}

TEST(DdsConvert, ZonePlanTravelsWithoutCellsAndIsCompletedByTheReceiver) {
  const LakeMap map = plan_map();
  const ZonePlan p = make_plan(map);
  ASSERT_GE(p.zones.size(), 2);
  const aquafel_idl::ZonePlan w = to_idl(p, 9);
  EXPECT_EQ(w.tick(), 9);
  aquafel_idl::ZonePlanPubSubType type;
  aquafel_idl::ZonePlan copy = w;
  EXPECT_LT(type.getSerializedSizeProvider(&copy)(), 200u);  // centres, radius, priorities: no cells
  ZonePlan r = from_idl(w);
  EXPECT_TRUE(r.zones.cells.empty());
  EXPECT_EQ(complete_zone_plan(map, 5, r), "");
  EXPECT_EQ(r.zones.radius, p.zones.radius);
  EXPECT_EQ(r.zones.centre, p.zones.centre);
  EXPECT_EQ(r.zones.peak, p.zones.peak);
  EXPECT_EQ(r.zones.cells, p.zones.cells);
  EXPECT_EQ(r.zones.zone_of, p.zones.zone_of);
  EXPECT_EQ(r.zones.priority, p.zones.priority);
  EXPECT_EQ(r.assignment, p.assignment);
  EXPECT_EQ(r.global_max_uncertainty, p.global_max_uncertainty);

  ZonePlan none;  // a plan without zones survives too
  none.assignment.assign(5, -1);
  ZonePlan rn = from_idl(to_idl(none));
  EXPECT_EQ(complete_zone_plan(map, 5, rn), "");
  EXPECT_EQ(rn.zones.size(), 0);
  EXPECT_EQ(rn.zones.zone_of, std::vector<int>(map.num_water(), -1));
}

TEST(DdsConvert, ZonePlanMalformedIsRefused) {
  const LakeMap map = plan_map();
  const aquafel_idl::ZonePlan good = to_idl(make_plan(map));
  auto bad = good;
  bad.peak().pop_back();
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
  bad = good;
  bad.assignment()[0] = 5;
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
  // What only the map can tell: the receiving role's check names the problem.
  bad = good;
  bad.centre()[1] = map.num_water();
  ZonePlan r = from_idl(bad);
  EXPECT_NE(complete_zone_plan(map, 5, r).find("not a water index"), std::string::npos);
  r = from_idl(good);
  EXPECT_NE(complete_zone_plan(map, 4, r).find("assignments for 4 vehicles"), std::string::npos);
}

ZoneModel make_model(int n) {
  ZoneModel m;
  m.zone = 3;
  for (int i = 0; i < n; ++i) {
    m.cells.push_back(100 + i + (i / 37) * 5);  // rows of 37 consecutive cells
    m.mean.push_back(std::sin(i * 0.01) * 3.0 + 0.123456789);
    m.stddev.push_back(1e-4 + std::abs(std::cos(i * 0.02)) * 0.5);
  }
  return m;
}

TEST(DdsConvert, ModelFloat32WithinPrecisionBound) {
  const ZoneModel m = make_model(6000);
  const aquafel_idl::ModelGrid w = to_idl(m, ModelEncoding::kFloat32, 5, 11);
  EXPECT_EQ(w.encoding(), aquafel_idl::FLOAT32_MEAN_STD);
  EXPECT_EQ(w.version(), 5u);
  EXPECT_EQ(w.tick(), 11);
  EXPECT_TRUE(w.mean64().empty());
  EXPECT_EQ(w.mean32().size(), 6000u);
  // 6000 cells in rows of 37: 163 runs instead of 6000 indices.
  EXPECT_EQ(w.cell_runs().size(), 2u * ((6000 + 36) / 37));
  const ZoneModel r = from_idl(w);
  EXPECT_EQ(r.zone, m.zone);
  EXPECT_EQ(r.cells, m.cells);
  ASSERT_EQ(r.mean.size(), m.mean.size());
  ASSERT_EQ(r.stddev.size(), m.stddev.size());
  const double eps = std::ldexp(1.0, -24);  // float32 round-to-nearest relative error
  for (std::size_t i = 0; i < m.mean.size(); ++i) {
    EXPECT_LE(std::abs(r.mean[i] - m.mean[i]), eps * std::abs(m.mean[i])) << i;
    EXPECT_LE(std::abs(r.stddev[i] - m.stddev[i]), eps * std::abs(m.stddev[i])) << i;
  }
}

TEST(DdsConvert, ModelFloat64IsExact) {
  const ZoneModel m = make_model(500);
  const aquafel_idl::ModelGrid w = to_idl(m, ModelEncoding::kFloat64);
  EXPECT_EQ(encoding_of(w), ModelEncoding::kFloat64);
  EXPECT_TRUE(w.mean32().empty());
  const ZoneModel r = from_idl(w);
  EXPECT_EQ(r.cells, m.cells);
  EXPECT_EQ(r.mean, m.mean);
  EXPECT_EQ(r.stddev, m.stddev);
}

// Moving pollution: the zone's drift and the node's evidence for the lake's current cross exactly
// (lock-step distributed == in-process); a profile beyond the IDL bound or holding NaN is refused.
TEST(DdsConvert, ModelCarriesTheDriftAndTheCurrentsEvidence) {
  ZoneModel m = make_model(50);
  m.drift = {0.01, -0.02};
  m.drift_gain = 12.5;
  m.clock = 207.25;
  m.current = {0.035, -0.035};
  m.current_gain = 7426.0;
  m.current_profile = {-3.5f, 0.0f, 18.25f, -1e30f};
  const aquafel_idl::ModelGrid w = to_idl(m, ModelEncoding::kFloat32);
  const ZoneModel r = from_idl(w);
  EXPECT_EQ(r.drift, m.drift);
  EXPECT_EQ(r.drift_gain, m.drift_gain);
  EXPECT_EQ(r.clock, m.clock);
  EXPECT_EQ(r.current, m.current);
  EXPECT_EQ(r.current_gain, m.current_gain);
  EXPECT_EQ(r.current_profile, m.current_profile);
  auto bad = w;
  bad.current_profile()[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
  bad = w;
  bad.current_x(std::numeric_limits<double>::infinity());
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
  m.current_profile.assign(4097, 0.0f);
  EXPECT_THROW(to_idl(m), std::invalid_argument);
}

TEST(DdsConvert, ModelFloat32SpecialValues) {
  ZoneModel m;
  m.zone = -1;
  m.cells = {5, 3, 4, 9};  // not ascending: still exact
  m.mean = {std::numeric_limits<double>::quiet_NaN(), 1e300, -1e300, 0.0};
  m.stddev = {std::numeric_limits<double>::infinity(), 1e-300, 1.0, 2.0};
  const ZoneModel r = from_idl(to_idl(m));
  EXPECT_EQ(r.cells, m.cells);
  EXPECT_TRUE(std::isnan(r.mean[0]));
  EXPECT_TRUE(std::isinf(r.mean[1]) && r.mean[1] > 0);
  EXPECT_TRUE(std::isinf(r.mean[2]) && r.mean[2] < 0);
  EXPECT_TRUE(std::isinf(r.stddev[0]));
  EXPECT_EQ(r.stddev[1], 0.0);
}

TEST(DdsConvert, ModelMalformedThrows) {
  const aquafel_idl::ModelGrid good = to_idl(make_model(100));
  auto bad = good;
  bad.mean32().pop_back();
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
  bad = good;
  bad.cell_count(bad.cell_count() + 1);
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
  bad = good;
  bad.cell_runs().push_back(7);
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
  bad = good;
  bad.mean64() = {1.0};
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
  ZoneModel inconsistent = make_model(10);
  inconsistent.stddev.pop_back();
  EXPECT_THROW(to_idl(inconsistent), std::invalid_argument);
}

/// What a zone node hands over: the values encoded and decoded in the core, the codes kept.
ZoneModel node_encoded(ZoneModel m, ModelCoding c) {
  m.coding = c;
  m.relative = relative_encoding(c.encoding);
  m.mean_code = encode_grid(m.mean, c.encoding);
  m.std_code = encode_grid(m.stddev, c.encoding);
  m.mean = decode_grid(m.mean_code);
  m.stddev = decode_grid(m.std_code);
  return m;
}

std::uint32_t serialized_size(aquafel_idl::ModelGrid& g) {
  aquafel_idl::ModelGridPubSubType t;
  return t.getSerializedSizeProvider(&g)();
}

TEST(DdsConvert, CompactModelsDeliverTheNodesValuesExactly) {
  const ZoneModel raw = make_model(3000);
  aquafel_idl::ModelGrid f32 = to_idl(raw, ModelEncoding::kFloat32);
  const std::uint32_t f32_bytes = serialized_size(f32);
  for (const char* spelling : {"f16", "q8", "q8-delta", "f16+deflate", "q8+deflate", "q8-delta+deflate", "f32+deflate", "f64+deflate"}) {
    ModelCoding c;
    ASSERT_TRUE(parse_model_coding(spelling, &c));
    const ZoneModel m = node_encoded(raw, c);
    aquafel_idl::ModelGrid w = to_idl(m, c, 2, 9);
    EXPECT_EQ(encoding_of(w), c.encoding) << spelling;
    EXPECT_EQ(w.deflated(), c.deflate);
    EXPECT_TRUE(w.mean32().empty() && w.mean64().empty());
    const ZoneModel r = from_idl(w);
    EXPECT_EQ(r.cells, m.cells);
    EXPECT_EQ(r.mean, m.mean) << spelling;  // bit for bit what the node holds
    EXPECT_EQ(r.stddev, m.stddev) << spelling;
    EXPECT_EQ(r.coding, c);
    EXPECT_EQ(r.relative, c.encoding == ModelEncoding::kQ8Delta);
    // Forwarding the received model re-sends the same codes.
    const ZoneModel again = from_idl(to_idl(r, c));
    EXPECT_EQ(again.mean, m.mean) << spelling;
    // The values shrink by the code width; the cell runs and the header stay (a few hundred bytes).
    const std::uint32_t bytes = serialized_size(w);
    if (!c.deflate) {
      EXPECT_EQ(w.payload().size(), 2 * m.cells.size() * bytes_per_value(c.encoding)) << spelling;
      EXPECT_LT(bytes - w.payload().size(), f32_bytes - 8 * m.cells.size() + 64) << spelling;
    } else {
      EXPECT_LT(w.payload().size(), 2 * m.cells.size() * bytes_per_value(c.encoding)) << spelling;
    }
    if (quantized(c.encoding)) {
      EXPECT_LT(3 * bytes, f32_bytes) << spelling;
    }
  }
  // Without the node's codes the converter encodes the values itself (not for q8-delta).
  const ZoneModel q = from_idl(to_idl(raw, ModelCoding{ModelEncoding::kQ8, false}));
  EXPECT_EQ(q.mean, decode_grid(encode_grid(raw.mean, ModelEncoding::kQ8)));
  EXPECT_THROW(to_idl(raw, ModelCoding{ModelEncoding::kQ8Delta, false}), std::invalid_argument);
  EXPECT_THROW(to_idl(node_encoded(raw, ModelCoding{ModelEncoding::kQ8Delta, false}), ModelEncoding::kFloat32),
               std::invalid_argument);
  ZoneModel nan = raw;
  nan.mean[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(to_idl(nan, ModelCoding{ModelEncoding::kQ8, true}), std::invalid_argument);
}

// p8-delta travels as the zone node's codes, and arrives as codes only: decoding needs the cells'
// places on the lake map, which the server's core has (MissionServer::decode_codes), not the edge.
TEST(DdsConvert, P8DeltaTravelsAsCodesForTheServersCoreToDecode) {
  const LakeMap map(60, 60, std::vector<std::uint8_t>(3600, 1), 100.0);
  ZoneModel m = make_model(3000);  // rows of 37 cells, 5 apart: left and upper neighbours exist
  const GridNeighbours nb = grid_neighbours(map, m.cells);
  for (const char* spelling : {"p8-delta", "p8-delta+deflate"}) {
    ModelCoding c;
    ASSERT_TRUE(parse_model_coding(spelling, &c));
    ZoneModel node = m;
    node.coding = c;
    node.relative = true;
    node.mean_code = encode_grid(m.mean, c.encoding, &nb);
    node.std_code = encode_grid(m.stddev, c.encoding, &nb);
    node.mean = decode_grid(node.mean_code, &nb);
    node.stddev = decode_grid(node.std_code, &nb);
    aquafel_idl::ModelGrid w = to_idl(node, c, 1, 4);
    EXPECT_EQ(w.encoding(), aquafel_idl::P8_DELTA_MEAN_STD);
    const ZoneModel r = from_idl(w);
    EXPECT_TRUE(r.relative);
    EXPECT_EQ(r.cells, node.cells);
    EXPECT_TRUE(r.mean.empty() && r.stddev.empty()) << spelling;
    EXPECT_EQ(r.mean_code.bytes, node.mean_code.bytes) << spelling;
    EXPECT_EQ(r.std_code.scale, node.std_code.scale);
    EXPECT_EQ(decode_grid(r.mean_code, &nb), node.mean) << spelling;  // bit for bit the node's
    EXPECT_EQ(decode_grid(r.std_code, &nb), node.stddev) << spelling;
    if (c.deflate) {
      aquafel_idl::ModelGrid f32 = to_idl(m, ModelEncoding::kFloat32);
      EXPECT_LT(4 * serialized_size(w), serialized_size(f32)) << spelling;
    }
    // A code 0 (outside -127..127) or a negative scale is refused at the edge.
    aquafel_idl::ModelGrid bad = to_idl(node, ModelCoding{c.encoding, false}, 1, 4);
    bad.payload()[5] = 0;
    EXPECT_THROW(from_idl(bad), std::invalid_argument);
    bad = to_idl(node, ModelCoding{c.encoding, false}, 1, 4);
    bad.mean_scale(-1.0);
    EXPECT_THROW(from_idl(bad), std::invalid_argument);
  }
  // The edge cannot make p8-delta codes itself (it has no map).
  ZoneModel values_only = m;
  values_only.relative = true;
  EXPECT_THROW(to_idl(values_only, ModelCoding{ModelEncoding::kP8Delta, true}), std::invalid_argument);
}

// Several water parameters: every further parameter's grid travels in the model's encoding and
// arrives as the node holds it; a grid that does not match the cells is refused.
TEST(DdsConvert, AModelCarriesOneGridPerParameterInEveryEncoding) {
  const ZoneModel first = make_model(800);
  for (const char* spelling : {"f64", "f32", "f16", "q8", "q8-delta", "f32+deflate", "q8-delta+deflate"}) {
    ModelCoding c;
    ASSERT_TRUE(parse_model_coding(spelling, &c));
    ZoneModel m = node_encoded(first, c);
    for (int k = 1; k <= 2; ++k) {
      ZoneModel other = first;
      for (double& v : other.mean) v = 0.3 * k - 0.5 * v;
      for (double& v : other.stddev) v *= 0.5 * k;
      if (c.encoding != ModelEncoding::kFloat64 && c.encoding != ModelEncoding::kFloat32) other = node_encoded(other, c);
      m.extra.push_back({other.mean, other.stddev, other.mean_code, other.std_code});
    }
    const ZoneModel r = from_idl(to_idl(m, c, 1, 1));
    ASSERT_EQ(r.extra.size(), 2u) << spelling;
    EXPECT_EQ(r.mean, m.mean) << spelling;
    for (std::size_t k = 0; k < 2; ++k) {
      if (c.encoding == ModelEncoding::kFloat32) {
        for (std::size_t j = 0; j < m.cells.size(); ++j)
          EXPECT_EQ(r.extra[k].mean[j], static_cast<double>(static_cast<float>(m.extra[k].mean[j])));
      } else {
        EXPECT_EQ(r.extra[k].mean, m.extra[k].mean) << spelling << " parameter " << k + 1;
        EXPECT_EQ(r.extra[k].stddev, m.extra[k].stddev) << spelling << " parameter " << k + 1;
      }
    }
  }
  ZoneModel bad = first;
  bad.extra.push_back({std::vector<double>(3, 0.0), std::vector<double>(3, 0.0), {}, {}});
  EXPECT_THROW(to_idl(bad, ModelEncoding::kFloat64), std::invalid_argument);
  // A received layer whose payload is short names the parameter.
  ModelCoding q;
  ASSERT_TRUE(parse_model_coding("q8", &q));
  ZoneModel m = node_encoded(first, q);
  m.extra.push_back({m.mean, m.stddev, m.mean_code, m.std_code});
  aquafel_idl::ModelGrid w = to_idl(m, q, 1, 1);
  w.extra()[0].payload().pop_back();
  try {
    from_idl(w);
    ADD_FAILURE() << "a short layer was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("ModelGrid parameter 1"), std::string::npos) << e.what();
  }
}

TEST(DdsConvert, CompactModelEmptyAndConstantGrids) {
  ZoneModel empty;
  empty.zone = 2;
  for (const char* spelling : {"q8", "q8-delta+deflate", "f16"}) {
    ModelCoding c;
    ASSERT_TRUE(parse_model_coding(spelling, &c));
    const ZoneModel r = from_idl(to_idl(node_encoded(empty, c), c));
    EXPECT_TRUE(r.cells.empty() && r.mean.empty() && r.stddev.empty()) << spelling;
  }
  ZoneModel flat = make_model(40);
  flat.mean.assign(40, 0.5);
  const ZoneModel r = from_idl(to_idl(flat, ModelCoding{ModelEncoding::kQ8, true}));
  EXPECT_EQ(r.mean, flat.mean);
}

TEST(DdsConvert, CompactModelMalformedIsRefused) {
  constexpr std::int32_t kHuge = 1 << 30;
  const ZoneModel q8 = node_encoded(make_model(200), ModelCoding{ModelEncoding::kQ8, false});
  const aquafel_idl::ModelGrid good = to_idl(q8, q8.coding);
  const aquafel_idl::ModelGrid good_z = to_idl(q8, ModelCoding{ModelEncoding::kQ8, true});
  auto refused = [](const aquafel_idl::ModelGrid& g, const std::string& words) {
    try {
      from_idl(g);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted; expected a refusal naming '" << words << "'";
  };
  auto bad = good;
  bad.payload().pop_back();
  refused(bad, "200 cells need 400");
  bad = good;
  bad.payload().push_back(1);
  refused(bad, "payload of 401 bytes");
  bad = good;
  bad.mean_scale(-0.5);
  refused(bad, "finite scale");
  bad = good;
  bad.std_offset(std::numeric_limits<double>::infinity());
  refused(bad, "finite offset");
  bad = good;
  bad.mean32() = {1.0f};
  refused(bad, "must be empty");
  bad = good;
  bad.encoding(static_cast<aquafel_idl::ModelEncoding>(42));
  refused(bad, "unknown encoding 42");
  bad = good;
  bad.deflated(true);  // raw codes are not a zlib stream (and the runs belong in the stream)
  refused(bad, "cell_runs must be empty");
  bad.cell_runs().clear();
  refused(bad, "zlib");
  bad = good_z;
  EXPECT_TRUE(bad.cell_runs().empty());
  bad.payload().resize(bad.payload().size() / 2);  // truncated stream
  refused(bad, "not a whole zlib stream");
  bad = good_z;
  bad.cell_count(150);  // the stream's runs say 200
  refused(bad, "describe 200 cells, cell_count says 150");
  bad = good_z;
  bad.cell_count(kHuge);
  refused(bad, "beyond");
  bad = good_z;  // a valid stream longer than 200 cells can need
  {
    std::vector<std::uint8_t> zeros(5000, 0), z(6000);
    uLongf len = z.size();
    ASSERT_EQ(compress(z.data(), &len, zeros.data(), zeros.size()), Z_OK);
    z.resize(len);
    bad.payload(z);
  }
  refused(bad, "longer than");
  auto typed = to_idl(q8, ModelEncoding::kFloat32);
  typed.payload() = {1, 2};
  refused(typed, "empty payload");
}

TEST(DdsConvert, RunLengthCoding) {
  EXPECT_TRUE(encode_runs({}).empty());
  EXPECT_EQ(encode_runs({4}), (std::vector<std::int32_t>{4, 1}));
  EXPECT_EQ(encode_runs({1, 2, 3, 7, 8, 2}), (std::vector<std::int32_t>{1, 3, 7, 2, 2, 1}));
  EXPECT_EQ(decode_runs({1, 3, 7, 2, 2, 1}, 6), (std::vector<int>{1, 2, 3, 7, 8, 2}));
  EXPECT_THROW(decode_runs({1, -1}), std::invalid_argument);
  EXPECT_THROW(decode_runs({1, 2}, 3), std::invalid_argument);
}

TEST(DdsConvert, CommandRoundTrip) {
  for (CommandKind k : {CommandKind::kMove, CommandKind::kSample, CommandKind::kSwitch, CommandKind::kFinish,
                        CommandKind::kShutdown}) {
    Command c;
    c.tick = 1234;
    c.kind = k;
    c.sample_vehicles = {0, 3, 4};
    c.attempt = 3;
    c.lost_vehicles = {2};
    c.lost_nodes = {1};
    c.server_zones = {0, 1};
    c.awaited_vehicles = {3, 4};
    c.awaited_nodes = {2};
    const Command r = from_idl(to_idl(c));
    EXPECT_EQ(r.tick, c.tick);
    EXPECT_EQ(r.kind, c.kind);
    EXPECT_EQ(r.sample_vehicles, c.sample_vehicles);
    EXPECT_EQ(r.attempt, 3);
    EXPECT_EQ(r.lost_vehicles, c.lost_vehicles);
    EXPECT_EQ(r.lost_nodes, c.lost_nodes);
    EXPECT_EQ(r.server_zones, c.server_zones);
    EXPECT_EQ(r.awaited_vehicles, c.awaited_vehicles);
    EXPECT_EQ(r.awaited_nodes, c.awaited_nodes);
  }
  aquafel_idl::Command bad;
  bad.kind(static_cast<aquafel_idl::CommandKind>(17));
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
}

TEST(DdsConvert, SessionMessagesRoundTrip) {
  const Hello h = from_idl(to_idl(Hello{{RoleKind::kNode, 3}, 77}));
  EXPECT_EQ(to_string(h.from), "node/3");
  EXPECT_EQ(h.boot, 77u);
  Welcome w;
  w.to = {RoleKind::kVehicle, 2};
  w.boot = 5;
  w.server_boot = 9;
  w.tick = 41;
  w.exploiting = true;
  w.has_state = true;
  w.state.vehicle = 2;
  w.state.distance = 12.5;
  w.state.zone = 1;
  w.server_zones = {1};
  const Welcome rw = from_idl(to_idl(w));
  EXPECT_EQ(to_string(rw.to), "vehicle/2");
  EXPECT_EQ(rw.server_boot, 9u);
  EXPECT_EQ(rw.tick, 41);
  EXPECT_TRUE(rw.has_state);
  EXPECT_EQ(rw.state.distance, 12.5);
  EXPECT_EQ(rw.state.zone, 1);
  EXPECT_EQ(rw.server_zones, w.server_zones);
  const SampleAck a = from_idl(to_idl(SampleAck{2, 1, 8, {4, 5, 9}}));
  EXPECT_EQ(a.learner, 2);
  EXPECT_EQ(a.vehicle, 1);
  EXPECT_EQ(a.seqs, (std::vector<std::uint64_t>{4, 5, 9}));
  ExplorationData d;
  d.zone = 1;
  d.tick = 17;
  Sample s;
  s.vehicle = 3;
  s.seq = 2;
  s.value = 0.25;
  d.samples = {s, s};
  const ExplorationData rd = from_idl(to_idl(d));
  EXPECT_EQ(rd.samples.size(), 2u);
  EXPECT_EQ(rd.samples[1].value, 0.25);
  d.zone = ExplorationData::kEveryZone;  // the one copy for every zone node
  EXPECT_EQ(from_idl(to_idl(d)).zone, ExplorationData::kEveryZone);
  d.zone = -2;
  EXPECT_THROW(from_idl(to_idl(d)), std::invalid_argument);
  aquafel_idl::Heartbeat bad_hb;
  bad_hb.id(-4);
  EXPECT_THROW(from_idl(bad_hb), std::invalid_argument);
}

TEST(DdsConvert, MissionRoundTrip) {
  MissionInfo m;
  m.scenario = "ypacarai-4asv";
  m.digest = "sha256:abcdef";
  m.map = "ypacarai";
  m.width = 100;
  m.height = 150;
  m.vehicles = 4;
  m.planner = Planner::kAquafelCentralized;
  m.profile = Profile::kImproved;
  m.phase = Phase::kExploitation;
  m.seed = 1ull << 63;
  m.lockstep = false;
  m.tick = 17;
  const MissionInfo r = from_idl(to_idl(m));
  EXPECT_EQ(r.scenario, m.scenario);
  EXPECT_EQ(r.digest, m.digest);
  EXPECT_EQ(r.map, m.map);
  EXPECT_EQ(r.width, m.width);
  EXPECT_EQ(r.height, m.height);
  EXPECT_EQ(r.vehicles, m.vehicles);
  EXPECT_EQ(r.planner, m.planner);
  EXPECT_EQ(r.profile, m.profile);
  EXPECT_EQ(r.phase, m.phase);
  EXPECT_EQ(r.seed, m.seed);
  EXPECT_EQ(r.lockstep, m.lockstep);
  EXPECT_EQ(r.tick, m.tick);
  for (Planner p : all_planners()) {
    m.planner = p;
    EXPECT_EQ(from_idl(to_idl(m)).planner, p);
  }
  auto bad = to_idl(m);
  bad.planner("nonsense");
  EXPECT_THROW(from_idl(bad), std::invalid_argument);
}

TEST(DdsConvert, StatusAndTrafficCounters) {
  TrafficReport t;
  t.topics["aquafel/sample"] = {10, 520, 3, 156};
  t.topics["aquafel/model"] = {0, 0, 2, 96000};
  RoleStatus s;
  s.role = "node";
  s.id = 2;
  s.tick = 300;
  s.counters.emplace_back("fits", 12);
  add_traffic_counters(t, s);
  s.text = "ok";
  const RoleStatus r = from_idl(to_idl(s));
  EXPECT_EQ(r.role, s.role);
  EXPECT_EQ(r.id, s.id);
  EXPECT_EQ(r.tick, s.tick);
  EXPECT_EQ(r.counters, s.counters);
  EXPECT_EQ(r.text, s.text);
  const TrafficReport back = traffic_from_counters(r);
  EXPECT_EQ(back.topics.size(), 2u);
  EXPECT_EQ(back.at("aquafel/sample"), t.topics["aquafel/sample"]);
  EXPECT_EQ(back.at("aquafel/model"), t.topics["aquafel/model"]);
  EXPECT_EQ(back.total().received_bytes, 96156u);
}

TEST(DdsTopics, RegistryIsConsistent) {
  ASSERT_EQ(all_topics().size(), 17u);
  for (std::size_t i = 0; i < all_topics().size(); ++i) {
    const TopicSpec& s = all_topics()[i];
    EXPECT_EQ(static_cast<std::size_t>(s.topic), i);
    EXPECT_EQ(&topic_spec(s.topic), &s);
    Topic found;
    ASSERT_TRUE(find_topic(wire_topic_name(s.name, false, 0), &found));
    EXPECT_EQ(found, s.topic);
    EXPECT_GE(s.max_instances, 0) << s.name;  // never -1
    EXPECT_GE(s.max_samples, 0) << s.name;
    EXPECT_GE(s.depth, 1) << s.name;
  }
  EXPECT_EQ(topic_spec(Topic::kSample).history, History::kKeepAll);
  EXPECT_EQ(topic_spec(Topic::kSample).durability, Durability::kTransientLocal);
  EXPECT_EQ(topic_spec(Topic::kCommand).history, History::kKeepAll);
  EXPECT_EQ(topic_spec(Topic::kStatus).reliability, Reliability::kBestEffort);
  EXPECT_STREQ(topic_name(Topic::kMission), "aquafel/mission");
  EXPECT_FALSE(find_topic("aquafel/nothing", nullptr));
}

}  // namespace
}  // namespace aquafel::dds
