// Compact zone-model encodings (aquafel/core/model_encoding.hpp): error bounds per encoding, q8's
// scale/offset edge cases, IEEE half rounding, and q8-delta's shared reference.
#include "aquafel/core/model_encoding.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "aquafel/core/server.hpp"
#include "aquafel/core/zone_node.hpp"
#include "test_maps.hpp"

namespace aquafel {
namespace {
using test::sample;
using test::square_lake;

std::vector<double> ramp(int n, double lo, double hi) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * std::sin(0.37 * i) * std::sin(0.37 * i);
  return v;
}

std::vector<double> round_trip(const std::vector<double>& v, ModelEncoding e) {
  return decode_grid(encode_grid(v, e));
}

TEST(ModelEncoding, SpellingsParseAndPrintBack) {
  for (const char* s : {"f64", "f32", "f16", "q8", "q8-delta", "p8-delta", "q8+deflate", "q8-delta+deflate",
                        "p8-delta+deflate", "f32+deflate"}) {
    ModelCoding c;
    ASSERT_TRUE(parse_model_coding(s, &c)) << s;
    EXPECT_EQ(to_string(c), s);
  }
  ModelCoding c{ModelEncoding::kQ8, true};
  for (const char* s : {"", "q4", "+deflate", "q8+zlib", "Q8", "q8 "}) EXPECT_FALSE(parse_model_coding(s, &c)) << s;
  EXPECT_EQ(c, (ModelCoding{ModelEncoding::kQ8, true}));  // untouched
  EXPECT_EQ(MissionConfig{}.model_coding, (ModelCoding{ModelEncoding::kP8Delta, true}));  // the default
}

TEST(ModelEncoding, FloatsRoundTripWithinTheirPrecision) {
  const std::vector<double> v = ramp(1000, -3.0, 7.0);
  EXPECT_EQ(round_trip(v, ModelEncoding::kFloat64), v);
  const auto f32 = round_trip(v, ModelEncoding::kFloat32);
  const auto f16 = round_trip(v, ModelEncoding::kFloat16);
  ASSERT_EQ(f32.size(), v.size());
  ASSERT_EQ(f16.size(), v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    EXPECT_EQ(f32[i], static_cast<double>(static_cast<float>(v[i])));  // exactly today's float32
    EXPECT_LE(std::abs(f16[i] - v[i]), std::abs(v[i]) * std::ldexp(1.0, -11) + std::ldexp(1.0, -25)) << v[i];
  }
  EXPECT_EQ(encode_grid(v, ModelEncoding::kFloat16).bytes.size(), 2 * v.size());
  EXPECT_EQ(encode_grid(v, ModelEncoding::kQ8).bytes.size(), v.size());
}

TEST(ModelEncoding, HalfRoundsToNearestEvenAndSaturates) {
  EXPECT_EQ(to_half(1.0), 0x3c00);
  EXPECT_EQ(to_half(-2.0), 0xc000);
  EXPECT_EQ(to_half(65504.0), 0x7bff);                      // largest half
  EXPECT_EQ(to_half(65520.0), 0x7c00);                      // halfway to 2^16: even is inf
  EXPECT_EQ(to_half(65519.99), 0x7bff);
  EXPECT_EQ(to_half(1e300), 0x7c00);
  EXPECT_EQ(to_half(-std::numeric_limits<double>::infinity()), 0xfc00);
  EXPECT_TRUE(std::isnan(from_half(to_half(std::numeric_limits<double>::quiet_NaN()))));
  EXPECT_EQ(to_half(1.0 + std::ldexp(1.0, -11)), 0x3c00);   // tie -> even (down)
  EXPECT_EQ(to_half(1.0 + 3 * std::ldexp(1.0, -11)), 0x3c02);  // tie -> even (up)
  EXPECT_EQ(to_half(1.0 + std::ldexp(1.0, -11) + 1e-12), 0x3c01);  // above the tie
  EXPECT_EQ(to_half(std::ldexp(1.0, -24)), 0x0001);         // smallest subnormal
  EXPECT_EQ(to_half(std::ldexp(1.0, -25)), 0x0000);         // tie -> even zero
  EXPECT_EQ(to_half(std::ldexp(1.5, -25)), 0x0001);
  EXPECT_EQ(to_half(std::ldexp(1023.5, -24)), 0x0400);      // subnormal rounds up to the smallest normal
  EXPECT_EQ(to_half(-0.0), 0x8000);
  EXPECT_EQ(to_half(1e-320), 0x0000);                       // double subnormal
  for (std::uint32_t h = 0; h < 0x10000; ++h) {             // every finite half is exact
    const auto x = static_cast<std::uint16_t>(h);
    if ((x & 0x7c00) == 0x7c00) continue;
    EXPECT_EQ(to_half(from_half(x)), x) << h;
  }
}

TEST(ModelEncoding, Q8ErrorIsAtMostHalfAStep) {
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{0.0, 1.0}, {-5.0, 2.5}, {1e-3, 1.001e-3}, {1e6, 2e6}}) {
    const std::vector<double> v = ramp(777, lo, hi);
    const EncodedGrid g = encode_grid(v, ModelEncoding::kQ8);
    double vlo = v[0], vhi = v[0];
    for (double x : v) vlo = std::min(vlo, x), vhi = std::max(vhi, x);
    EXPECT_EQ(g.offset, vlo);
    EXPECT_NEAR(g.scale, (vhi - vlo) / 255.0, 1e-15 * std::abs(vhi));
    const auto d = decode_grid(g);
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_LE(std::abs(d[i] - v[i]), 0.5 * g.scale * (1 + 1e-9) + 1e-12 * std::abs(v[i]));
  }
}

TEST(ModelEncoding, Q8EdgeCases) {
  // Constant grid: scale 0, exact.
  const EncodedGrid c = encode_grid(std::vector<double>(50, 0.25), ModelEncoding::kQ8);
  EXPECT_EQ(c.scale, 0.0);
  EXPECT_EQ(c.offset, 0.25);
  EXPECT_EQ(decode_grid(c), std::vector<double>(50, 0.25));
  // Empty grid.
  const EncodedGrid e = encode_grid({}, ModelEncoding::kQ8Delta);
  EXPECT_TRUE(e.bytes.empty());
  EXPECT_TRUE(decode_grid(e).empty());
  // Extremes: min and max are kept (codes 0 and 255); a range beyond double's is refused.
  const auto x = decode_grid(encode_grid({-1e300, 0.0, 1e300}, ModelEncoding::kQ8));
  EXPECT_EQ(x[0], -1e300);
  EXPECT_NEAR(x[2], 1e300, 1e286);
  const double big = std::numeric_limits<double>::max();
  EXPECT_THROW(encode_grid({-big, big}, ModelEncoding::kQ8), std::invalid_argument);
  // Non-finite values are refused.
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(encode_grid({0.0, bad, 1.0}, ModelEncoding::kQ8), std::invalid_argument);
    EXPECT_THROW(encode_grid({bad}, ModelEncoding::kQ8Delta), std::invalid_argument);
  }
  // A malformed grid is refused on decode.
  EncodedGrid g = encode_grid({1.0, 2.0}, ModelEncoding::kQ8);
  g.scale = -1.0;
  EXPECT_THROW(decode_grid(g), std::invalid_argument);
  g.scale = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(decode_grid(g), std::invalid_argument);
  EncodedGrid h = encode_grid({1.0, 2.0, 3.0}, ModelEncoding::kFloat16);
  h.bytes.pop_back();
  EXPECT_THROW(decode_grid(h), std::invalid_argument);
}

// q8-delta: the zone node sends differences from exploration_model(its exploration data) and the
// server adds exploration_model(its exploration samples): the same function on the same samples.
TEST(ModelEncoding, Q8DeltaAddsBackTheSameExplorationModel) {
  const LakeMap map = square_lake();
  MissionConfig m = make_mission(Planner::kAquafelFederated, Profile::kReference, 4, 20.0);
  MissionServer server(map, m);
  std::vector<Sample> exploration;
  for (int i = 0; i < 24; ++i) {
    exploration.push_back(sample(i % 4, 3.5 + i, 3.5 + (i * 7) % 14, 0.3 + 0.02 * i));
    exploration.back().tick = 10 * i;  // slow enough for the speed screen
  }
  for (const Sample& s : exploration) ASSERT_TRUE(server.on_sample(s)) << server.last_rejection();
  ASSERT_EQ(server.central_samples().size(), exploration.size());

  // The reference both sides compute equals the server's own exploration model to rounding.
  std::vector<std::vector<double>> ref_means, ref_sds;
  exploration_model(map, m.gp, server.central_samples(), ref_means, ref_sds);
  ASSERT_EQ(ref_means.size(), 1u);
  std::vector<double> ref_mean = ref_means[0], ref_sd = ref_sds[0];
  const std::vector<double> central_mean = server.current_mean({});
  ASSERT_EQ(ref_mean.size(), central_mean.size());
  for (std::size_t i = 0; i < ref_mean.size(); ++i) EXPECT_NEAR(ref_mean[i], central_mean[i], 1e-9);

  ZonePlan plan;
  std::vector<double> field(map.num_water(), 0.0);
  field[map.water_index({10, 10})] = 1.0;
  plan.zones = compute_action_zones(map, field, 4, 5.0, 0.33);
  plan.assignment = {0, 0, -1, -1};
  auto zone_model = [&](ModelEncoding e) {
    MissionConfig c = m;
    c.model_coding = ModelCoding{e, false};
    ZoneNode node(map, c, 0);
    for (const Sample& s : exploration) EXPECT_TRUE(node.on_exploration_sample(s));
    node.on_plan(plan);
    Sample a = sample(0, 10.5, 10.5, 0.9), b = sample(1, 11.5, 9.5, 0.8);
    a.tick = b.tick = 300;
    EXPECT_TRUE(node.on_sample(a)) << node.last_rejection();
    EXPECT_TRUE(node.on_sample(b)) << node.last_rejection();
    node.end_sampling_event();
    return node.model(false);
  };
  const ZoneModel exact = zone_model(ModelEncoding::kFloat64);
  for (ModelEncoding e : {ModelEncoding::kQ8Delta, ModelEncoding::kP8Delta}) {
  SCOPED_TRACE(to_string(e));
  const ZoneModel delta = zone_model(e);
  ASSERT_FALSE(exact.cells.empty());
  EXPECT_FALSE(exact.relative);
  EXPECT_TRUE(delta.relative);
  EXPECT_EQ(delta.mean_code.bytes.size(), delta.cells.size());
  EXPECT_THROW(fuse_models(FusionMode::kReplace, {delta}, ref_mean, ref_sd), std::invalid_argument);

  // The server resolves it to the node's model within half a q8 step of the difference.
  server.on_zone_model(delta);
  std::vector<double> mean, sd;
  server.final_map(mean, sd);
  for (std::size_t j = 0; j < exact.cells.size(); ++j) {
    const int i = exact.cells[j];
    EXPECT_EQ(mean[i], ref_mean[i] + delta.mean[j]);  // bit for bit: the same reference
    EXPECT_NEAR(mean[i], exact.mean[j], 0.5 * delta.mean_code.scale * (1 + 1e-9) + 1e-12);
    EXPECT_NEAR(sd[i], exact.stddev[j], 0.5 * delta.std_code.scale * (1 + 1e-9) + 1e-12);
  }
  // current_mean (the checkpoints) resolves the same way.
  EXPECT_EQ(server.current_mean({delta}), mean);
  // Over DDS a p8-delta model arrives as codes only (the edge has no map): the server decodes
  // the node's values, bit for bit; q8-delta arrives decoded and is left alone.
  ZoneModel codes = delta;
  codes.mean.clear();
  codes.stddev.clear();
  EXPECT_EQ(server.decode_codes(codes), "");
  if (predictive(e)) {
    EXPECT_EQ(codes.mean, delta.mean);
    EXPECT_EQ(codes.stddev, delta.stddev);
    ZoneModel broken = delta;
    broken.mean.clear();
    broken.mean_code.bytes.pop_back();
    EXPECT_NE(server.decode_codes(broken).find("does not decode"), std::string::npos);
  } else {
    EXPECT_TRUE(codes.mean.empty());
  }
  }
}

// p8-delta on a smooth field: every value within half its step, and the step far finer than q8's
// (the field's range / 255), because a cell is predicted from its decoded neighbours.
TEST(ModelEncoding, P8ErrorIsAtMostHalfAStepAndFinerThanQ8OnSmoothFields) {
  // A square lake, and lakes whose shores cut the rows (an ellipse; an L with a lobe whose first
  // cells have no left or upper neighbour): the shore's predictions must not set the step.
  for (const LakeMap& map : {square_lake(), test::ellipse_map(41, 29), test::l_shape_map(30, 24)}) {
  SCOPED_TRACE(map.name());
  std::vector<int> cells;
  for (int i = 0; i < map.num_water(); ++i) cells.push_back(i);
  const GridNeighbours nb = grid_neighbours(map, cells);
  ASSERT_EQ(nb.at.size(), cells.size());
  auto field = [&](double cx, double cy, double width, bool step_edge) {
    std::vector<double> v;
    for (int i : cells) {
      const Cell c = map.water_cells()[static_cast<std::size_t>(i)];
      const double r2 = (c.x - cx) * (c.x - cx) + (c.y - cy) * (c.y - cy);
      v.push_back(0.4 * std::exp(-r2 / (2 * width * width)) - 0.05 + (step_edge && c.x > cx ? 0.3 : 0.0));
    }
    return v;
  };
  for (bool edge : {false, true}) {
    SCOPED_TRACE(edge ? "with a step" : "smooth");
    const std::vector<double> v = field(9.0, 11.0, 4.0, edge);
    const EncodedGrid g = encode_grid(v, ModelEncoding::kP8Delta, &nb);
    EXPECT_EQ(g.bytes.size(), v.size());
    EXPECT_EQ(g.offset, 0.0);
    const EncodedGrid q = encode_grid(v, ModelEncoding::kQ8);
    if (!edge) {
      EXPECT_LT(g.scale, q.scale / 4) << "p8 " << g.scale << ", q8 " << q.scale;
    }
    const auto d = decode_grid(g, &nb);
    ASSERT_EQ(d.size(), v.size());
    for (std::size_t j = 0; j < v.size(); ++j) EXPECT_LE(std::abs(d[j] - v[j]), 0.5 * g.scale * (1 + 1e-9) + 1e-15) << j;
    // A least scale (the zone node's std: q8's step) is kept.
    const EncodedGrid coarse = encode_grid(v, ModelEncoding::kP8Delta, &nb, q.scale);
    EXPECT_GE(coarse.scale, q.scale);
    const auto dc = decode_grid(coarse, &nb);
    for (std::size_t j = 0; j < v.size(); ++j) EXPECT_LE(std::abs(dc[j] - v[j]), 0.5 * coarse.scale * (1 + 1e-9) + 1e-15) << j;
  }
  }
  const LakeMap map = square_lake();
  // A zone's cells (a subset, in water order) have neighbours only among themselves, before them.
  std::vector<int> zone;
  for (int i = 0; i < map.num_water(); i += 3) zone.push_back(i);
  const GridNeighbours zn = grid_neighbours(map, zone);
  for (std::size_t j = 0; j < zone.size(); ++j)
    for (int k : zn.at[j]) EXPECT_LT(k, static_cast<int>(j));
}

TEST(ModelEncoding, P8EdgeCases) {
  const LakeMap map = square_lake();
  const std::vector<int> cells = {0, 1, 2, 3};
  const GridNeighbours nb = grid_neighbours(map, cells);
  // Without the cells' places, or with another grid's, p8-delta neither encodes nor decodes.
  EXPECT_THROW(encode_grid({0.1, 0.2, 0.3, 0.4}, ModelEncoding::kP8Delta), std::invalid_argument);
  EXPECT_THROW(encode_grid({0.1, 0.2}, ModelEncoding::kP8Delta, &nb), std::invalid_argument);
  const EncodedGrid g = encode_grid({0.1, 0.2, 0.3, 0.4}, ModelEncoding::kP8Delta, &nb);
  EXPECT_THROW(decode_grid(g), std::invalid_argument);
  // Zero (no difference from the exploration model): scale 0, exact. A constant: one step is the
  // first value (predicted 0), every other value is predicted exactly. Empty: nothing.
  const EncodedGrid z = encode_grid(std::vector<double>(4, 0.0), ModelEncoding::kP8Delta, &nb);
  EXPECT_EQ(z.scale, 0.0);
  EXPECT_EQ(decode_grid(z, &nb), std::vector<double>(4, 0.0));
  const EncodedGrid c = encode_grid(std::vector<double>(4, 0.25), ModelEncoding::kP8Delta, &nb);
  EXPECT_NEAR(c.scale, 0.25 / 125, 1e-15);
  for (double x : decode_grid(c, &nb)) EXPECT_NEAR(x, 0.25, 1e-15);
  GridNeighbours none;
  EXPECT_TRUE(encode_grid({}, ModelEncoding::kP8Delta, &none).bytes.empty());
  // Non-finite values, malformed codes and cells off the map are refused.
  EXPECT_THROW(encode_grid({0.1, std::nan(""), 0.3, 0.4}, ModelEncoding::kP8Delta, &nb), std::invalid_argument);
  EncodedGrid bad = g;
  bad.bytes[1] = 0;
  EXPECT_THROW(decode_grid(bad, &nb), std::invalid_argument);
  bad = g;
  bad.scale = -1;
  EXPECT_THROW(decode_grid(bad, &nb), std::invalid_argument);
  bad = g;
  bad.offset = 1;
  EXPECT_THROW(decode_grid(bad, &nb), std::invalid_argument);
  EXPECT_THROW(grid_neighbours(map, {map.num_water()}), std::out_of_range);
  EXPECT_THROW(grid_neighbours(map, {-1}), std::out_of_range);
}

}  // namespace
}  // namespace aquafel
