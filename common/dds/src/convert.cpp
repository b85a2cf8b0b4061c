#include "aquafel/dds/convert.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <zlib.h>

#include "aquafel/core/server.hpp"

namespace aquafel::dds {
namespace {

/// A model grid describes at most this many cells (1M cells of 100 m: 10,000 km^2); from_idl
/// refuses more before allocating for them.
constexpr std::int32_t kMaxModelCells = 1 << 20;
constexpr std::size_t kMaxModelLayers = 7;  // further water parameters (IDL bound)
constexpr std::size_t kMaxDriftProfile = 4096;  // points of the drift search grid (IDL bound)

[[noreturn]] void bad(const std::string& what) {
  throw std::invalid_argument("malformed message: " + what);
}

aquafel_idl::Point to_point(Vec2 v) {
  aquafel_idl::Point p;
  p.x(v.x);
  p.y(v.y);
  return p;
}
Vec2 from_point(const aquafel_idl::Point& p) { return {p.x(), p.y()}; }

std::vector<std::int32_t> to_i32(const std::vector<int>& v) { return {v.begin(), v.end()}; }
std::vector<int> from_i32(const std::vector<std::int32_t>& v) { return {v.begin(), v.end()}; }

float narrow(double v) {
  if (std::isnan(v)) return std::numeric_limits<float>::quiet_NaN();
  if (v > std::numeric_limits<float>::max()) return std::numeric_limits<float>::infinity();
  if (v < -std::numeric_limits<float>::max()) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(v);
}

}  // namespace

// ---- commands, status --------------------------------------------------------------------

void add_traffic_counters(const TrafficReport& report, RoleStatus& status) {
  for (const auto& [topic, e] : report.topics) {
    status.counters.emplace_back(topic + "/tx_messages", static_cast<std::int64_t>(e.sent_messages));
    status.counters.emplace_back(topic + "/tx_bytes", static_cast<std::int64_t>(e.sent_bytes));
    status.counters.emplace_back(topic + "/rx_messages", static_cast<std::int64_t>(e.received_messages));
    status.counters.emplace_back(topic + "/rx_bytes", static_cast<std::int64_t>(e.received_bytes));
  }
}

TrafficReport traffic_from_counters(const RoleStatus& status) {
  TrafficReport r;
  const std::pair<const char*, std::uint64_t TrafficEntry::*> fields[] = {
      {"/tx_messages", &TrafficEntry::sent_messages},
      {"/tx_bytes", &TrafficEntry::sent_bytes},
      {"/rx_messages", &TrafficEntry::received_messages},
      {"/rx_bytes", &TrafficEntry::received_bytes},
  };
  for (const auto& [name, value] : status.counters) {
    for (const auto& [suffix, member] : fields) {
      const std::string s(suffix);
      if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0) {
        r.topics[name.substr(0, name.size() - s.size())].*member = static_cast<std::uint64_t>(value);
        break;
      }
    }
  }
  return r;
}

// ---- vehicle state, sample ------------------------------------------------------------------

aquafel_idl::VehicleState to_idl(const VehicleState& s) {
  aquafel_idl::VehicleState o;
  o.vehicle(s.vehicle);
  o.tick(s.tick);
  o.x(s.position.x);
  o.y(s.position.y);
  o.vx(s.velocity.x);
  o.vy(s.velocity.y);
  o.reading(s.reading);
  o.distance(s.distance);
  o.pbest_x(s.pbest.x);
  o.pbest_y(s.pbest.y);
  o.pbest_value(s.pbest_value);
  o.done(s.done);
  o.zone(s.zone);
  o.unacked(s.unacked);
  o.awaiting_learner(s.awaiting_learner);
  return o;
}

VehicleState from_idl(const aquafel_idl::VehicleState& s) {
  VehicleState o;
  o.vehicle = s.vehicle();
  o.tick = s.tick();
  o.position = {s.x(), s.y()};
  o.velocity = {s.vx(), s.vy()};
  o.reading = s.reading();
  o.distance = s.distance();
  o.pbest = {s.pbest_x(), s.pbest_y()};
  o.pbest_value = s.pbest_value();
  o.done = s.done();
  o.zone = s.zone();
  if (s.unacked() < 0) bad("vehicle state with a negative unacknowledged count " + std::to_string(s.unacked()));
  o.unacked = s.unacked();
  o.awaiting_learner = s.awaiting_learner();
  return o;
}

aquafel_idl::Sample to_idl(const Sample& s, int learner) {
  aquafel_idl::Sample o;
  o.vehicle(s.vehicle);
  o.boot(s.boot);
  o.seq(s.seq);
  o.tick(s.tick);
  o.x(s.position.x);
  o.y(s.position.y);
  o.value(s.value);
  o.clock(s.clock);
  o.learner(learner);
  o.more(s.extra);
  return o;
}

Sample from_idl(const aquafel_idl::Sample& s) {
  Sample o;
  o.vehicle = s.vehicle();
  o.boot = s.boot();
  o.seq = s.seq();
  o.tick = s.tick();
  o.position = {s.x(), s.y()};
  o.value = s.value();
  o.clock = s.clock();
  o.extra = s.more();
  return o;
}

// ---- guidance, fit report ---------------------------------------------------------------------

aquafel_idl::Guidance to_idl(const Guidance& g, std::int64_t tick) {
  aquafel_idl::Guidance o;
  o.swarm(g.swarm);
  o.version(g.version);
  o.tick(tick);
  o.c1(g.coeff.c1);
  o.c2(g.coeff.c2);
  o.c3(g.coeff.c3);
  o.c4(g.coeff.c4);
  o.inertia(g.inertia);
  o.gbest(to_point(g.gbest));
  o.max_uncertainty(to_point(g.max_uncertainty));
  o.max_mean(to_point(g.max_mean));
  o.uncertainty_targets().reserve(g.uncertainty_targets.size());
  for (Vec2 t : g.uncertainty_targets) o.uncertainty_targets().push_back(to_point(t));
  return o;
}

Guidance from_idl(const aquafel_idl::Guidance& g) {
  Guidance o;
  o.swarm = g.swarm();
  o.version = g.version();
  o.coeff = {g.c1(), g.c2(), g.c3(), g.c4()};
  o.inertia = g.inertia();
  o.gbest = from_point(g.gbest());
  o.max_uncertainty = from_point(g.max_uncertainty());
  o.max_mean = from_point(g.max_mean());
  o.uncertainty_targets.reserve(g.uncertainty_targets().size());
  for (const auto& p : g.uncertainty_targets()) o.uncertainty_targets.push_back(from_point(p));
  return o;
}

aquafel_idl::FitReport to_idl(const FitReport& r, std::int64_t tick) {
  aquafel_idl::FitReport o;
  o.learner(r.learner);
  o.tick(tick);
  o.vehicles(to_i32(r.vehicles));
  o.length_scales(r.length_scales);
  o.fits(r.fits);
  o.total(r.total);
  o.refused(r.refused);
  return o;
}

FitReport from_idl(const aquafel_idl::FitReport& r) {
  if (r.vehicles().size() != r.length_scales().size()) {
    bad("FitReport: " + std::to_string(r.vehicles().size()) + " vehicles but " +
        std::to_string(r.length_scales().size()) + " length_scales");
  }
  FitReport o;
  o.learner = r.learner();
  o.vehicles = from_i32(r.vehicles());
  o.length_scales = r.length_scales();
  o.fits = r.fits();
  o.total = r.total();
  if (r.refused() < 0) bad("FitReport: a negative refused count " + std::to_string(r.refused()));
  o.refused = r.refused();
  return o;
}

// ---- zone plan ------------------------------------------------------------------------------

aquafel_idl::ZonePlan to_idl(const ZonePlan& p, std::int64_t tick) {
  const ActionZones& z = p.zones;
  aquafel_idl::ZonePlan o;
  o.tick(tick);
  o.radius(z.radius);
  o.centre(to_i32(z.centre));
  o.peak(z.peak);
  o.priority(z.priority);
  o.assignment(to_i32(p.assignment));
  o.global_max_uncertainty_x(p.global_max_uncertainty.x);
  o.global_max_uncertainty_y(p.global_max_uncertainty.y);
  return o;
}

// Without its cells: the receiving role completes it against its map (complete_zone_plan).
ZonePlan from_idl(const aquafel_idl::ZonePlan& p) {
  const std::size_t zones = p.centre().size();
  if (p.peak().size() != zones || p.priority().size() != zones) {
    bad("ZonePlan: centre/peak/priority sizes differ (" + std::to_string(zones) + " centres)");
  }
  for (std::int32_t z : p.assignment()) {
    if (z < -1 || z >= static_cast<std::int32_t>(zones)) bad("ZonePlan: assignment holds " + std::to_string(z));
  }
  ZonePlan o;
  ActionZones& z = o.zones;
  z.radius = p.radius();
  z.centre = from_i32(p.centre());
  z.peak = p.peak();
  z.priority = p.priority();
  o.assignment = from_i32(p.assignment());
  o.global_max_uncertainty = {p.global_max_uncertainty_x(), p.global_max_uncertainty_y()};
  return o;
}

// ---- model grid -----------------------------------------------------------------------------

std::vector<std::int32_t> encode_runs(const std::vector<int>& indices) {
  std::vector<std::int32_t> runs;
  std::size_t i = 0;
  while (i < indices.size()) {
    std::size_t j = i + 1;
    while (j < indices.size() && static_cast<long long>(indices[j]) == static_cast<long long>(indices[j - 1]) + 1) ++j;
    runs.push_back(indices[i]);
    runs.push_back(static_cast<std::int32_t>(j - i));
    i = j;
  }
  return runs;
}

std::vector<int> decode_runs(const std::vector<std::int32_t>& runs, long long expected_count) {
  if (runs.size() % 2 != 0) bad("cell_runs has an odd length");
  long long total = 0;
  for (std::size_t i = 1; i < runs.size(); i += 2) {
    if (runs[i] < 0) bad("cell_runs has a negative count");
    total += runs[i];
  }
  if (expected_count >= 0 && total != expected_count) {
    bad("cell_runs describe " + std::to_string(total) + " cells, cell_count says " +
        std::to_string(expected_count));
  }
  std::vector<int> cells;
  cells.reserve(static_cast<std::size_t>(total));
  for (std::size_t i = 0; i < runs.size(); i += 2) {
    const long long first = runs[i];
    if (first + runs[i + 1] - 1 > std::numeric_limits<int>::max()) bad("cell_runs overflow");
    for (std::int32_t k = 0; k < runs[i + 1]; ++k) cells.push_back(static_cast<int>(first + k));
  }
  return cells;
}

namespace {

aquafel_idl::ModelEncoding idl_encoding(ModelEncoding e) {
  switch (e) {
    case ModelEncoding::kFloat32: return aquafel_idl::FLOAT32_MEAN_STD;
    case ModelEncoding::kFloat64: return aquafel_idl::FLOAT64_MEAN_STD;
    case ModelEncoding::kFloat16: return aquafel_idl::FLOAT16_MEAN_STD;
    case ModelEncoding::kQ8: return aquafel_idl::Q8_MEAN_STD;
    case ModelEncoding::kQ8Delta: return aquafel_idl::Q8_DELTA_MEAN_STD;
    case ModelEncoding::kP8Delta: return aquafel_idl::P8_DELTA_MEAN_STD;
  }
  return aquafel_idl::FLOAT32_MEAN_STD;
}

/// The node's codes when they are of this encoding and size, else the values encoded now.
EncodedGrid codes_of(const EncodedGrid& kept, const std::vector<double>& values, ModelEncoding e) {
  if (kept.encoding == e && kept.bytes.size() == values.size() * bytes_per_value(e)) return kept;
  if (predictive(e)) throw std::invalid_argument("to_idl(ZoneModel): p8-delta needs the zone node's codes (ZoneNode::model)");
  return encode_grid(values, e);
}

/// Whether a deflated grid's codes are difference-filtered: q8 and q8-delta (p8-delta's codes are
/// prediction errors already).
bool difference_filtered(ModelEncoding e) { return quantized(e) && !predictive(e); }

/// Deflated q8 codes are first difference-filtered per grid (code[i] - code[i-1] mod 256, like
/// PNG's "Sub"): neighbouring cells of a smooth model differ by a few steps, which deflate codes in
/// 2-3 bits instead of 8. Lossless; undone after inflating.
void difference_filter(std::uint8_t* p, std::size_t n) {
  for (std::size_t i = n; i-- > 1;) p[i] = static_cast<std::uint8_t>(p[i] - p[i - 1]);
}
void undo_difference_filter(std::uint8_t* p, std::size_t n) {
  for (std::size_t i = 1; i < n; ++i) p[i] = static_cast<std::uint8_t>(p[i] + p[i - 1]);
}

/// Deflated grids carry their cell runs in the stream, as LEB128 varints: the number of runs,
/// then per run zigzag(first - end of the previous run) and count (a zone's rows: 2-3 bytes per
/// run instead of 8).
void put_varint(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (; v >= 0x80; v >>= 7) out.push_back(static_cast<std::uint8_t>(v | 0x80));
  out.push_back(static_cast<std::uint8_t>(v));
}
std::uint64_t get_varint(const std::vector<std::uint8_t>& in, std::size_t& at) {
  std::uint64_t v = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (at >= in.size()) bad("ModelGrid: the deflated cell runs end early");
    const std::uint8_t b = in[at++];
    v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
    if (!(b & 0x80)) return v;
  }
  bad("ModelGrid: a deflated cell run is not a varint");
}
std::vector<std::uint8_t> packed_runs(const std::vector<std::int32_t>& runs) {
  std::vector<std::uint8_t> out;
  put_varint(out, runs.size() / 2);
  std::int64_t end = 0;
  for (std::size_t i = 0; i + 1 < runs.size(); i += 2) {
    const std::int64_t gap = std::int64_t{runs[i]} - end;
    put_varint(out, gap >= 0 ? std::uint64_t(gap) << 1 : (std::uint64_t(-(gap + 1)) << 1) | 1);
    put_varint(out, static_cast<std::uint64_t>(runs[i + 1]));
    end = std::int64_t{runs[i]} + runs[i + 1];
  }
  return out;
}
std::vector<std::int32_t> unpacked_runs(const std::vector<std::uint8_t>& in, std::size_t& at, std::size_t max_runs) {
  const std::uint64_t count = get_varint(in, at);
  if (count > max_runs) bad("ModelGrid: " + std::to_string(count) + " deflated cell runs for " + std::to_string(max_runs) + " cells");
  std::vector<std::int32_t> runs;
  std::int64_t end = 0;
  for (std::uint64_t r = 0; r < count; ++r) {
    const std::uint64_t z = get_varint(in, at), c = get_varint(in, at);
    const std::int64_t gap = (z & 1) ? -static_cast<std::int64_t>(z >> 1) - 1 : static_cast<std::int64_t>(z >> 1);
    const std::int64_t first = end + gap;
    if (z >> 62 || first < 0 || first > std::numeric_limits<std::int32_t>::max() || c > std::uint64_t(max_runs))
      bad("ModelGrid: a deflated cell run is out of range");
    runs.push_back(static_cast<std::int32_t>(first));
    runs.push_back(static_cast<std::int32_t>(c));
    end = first + static_cast<std::int64_t>(c);
  }
  return runs;
}

std::vector<std::uint8_t> deflate_bytes(const std::vector<std::uint8_t>& in) {
  uLongf n = compressBound(static_cast<uLong>(in.size()));
  std::vector<std::uint8_t> out(n);
  if (compress2(out.data(), &n, in.data(), static_cast<uLong>(in.size()), Z_BEST_COMPRESSION) != Z_OK)
    throw std::runtime_error("to_idl(ZoneModel): zlib compress2 failed");
  out.resize(n);
  return out;
}

std::vector<std::uint8_t> inflate_bytes(const std::vector<std::uint8_t>& in, std::size_t expected) {
  // `expected` bounds the output: uncompress writes at most that much (a longer stream is
  // Z_BUF_ERROR).
  std::vector<std::uint8_t> out(expected);
  uLongf n = static_cast<uLongf>(expected);
  const int rc = uncompress(out.data(), &n, in.data(), static_cast<uLong>(in.size()));
  if (rc == Z_BUF_ERROR && !in.empty())
    bad("ModelGrid: the deflated payload is longer than the " + std::to_string(expected) + " bytes its cells can need");
  if (rc != Z_OK) bad("ModelGrid: the payload is not a whole zlib stream (zlib error " + std::to_string(rc) + ")");
  out.resize(n);
  return out;
}

}  // namespace

aquafel_idl::ModelGrid to_idl(const ZoneModel& m, ModelEncoding encoding, std::uint64_t version,
                              std::int64_t tick) {
  return to_idl(m, ModelCoding{encoding, false}, version, tick);
}

namespace {
/// A grid's values, as ModelGrid (parameter 0, `cells` given: a deflated stream starts with the
/// cell runs) or ModelLayerGrid (a further parameter) carries them.
template <class G>
void put_values(G& o, const std::vector<double>& mean, const std::vector<double>& sd, const EncodedGrid& mean_code,
                const EncodedGrid& std_code, ModelCoding coding, const std::vector<int>* cells) {
  const ModelEncoding e = coding.encoding;
  if (!coding.deflate && e == ModelEncoding::kFloat32) {
    o.mean32().reserve(mean.size());
    o.std32().reserve(sd.size());
    for (double v : mean) o.mean32().push_back(narrow(v));
    for (double v : sd) o.std32().push_back(narrow(v));
    return;
  }
  if (!coding.deflate && e == ModelEncoding::kFloat64) {
    o.mean64(mean);
    o.std64(sd);
    return;
  }
  const EncodedGrid mc = codes_of(mean_code, mean, e), sc = codes_of(std_code, sd, e);
  std::vector<std::uint8_t> payload = mc.bytes;
  payload.insert(payload.end(), sc.bytes.begin(), sc.bytes.end());
  if (coding.deflate && difference_filtered(e)) {
    difference_filter(payload.data(), mc.bytes.size());
    difference_filter(payload.data() + mc.bytes.size(), sc.bytes.size());
  }
  o.mean_offset(mc.offset);
  o.mean_scale(mc.scale);
  o.std_offset(sc.offset);
  o.std_scale(sc.scale);
  if (coding.deflate) {
    std::vector<std::uint8_t> stream = cells ? packed_runs(encode_runs(*cells)) : std::vector<std::uint8_t>{};
    stream.insert(stream.end(), payload.begin(), payload.end());
    o.payload(deflate_bytes(stream));
  } else {
    o.payload(std::move(payload));
  }
}

/// The values of a grid of n cells (`stream`: its inflated payload, the codes from `at`).
template <class G>
void get_values(const G& m, std::size_t n, ModelCoding coding, const std::vector<std::uint8_t>& stream, std::size_t at,
                std::vector<double>& mean, std::vector<double>& sd, EncodedGrid& mean_code, EncodedGrid& std_code,
                const std::string& what) {
  const ModelEncoding e = coding.encoding;
  const bool typed = !coding.deflate && (e == ModelEncoding::kFloat32 || e == ModelEncoding::kFloat64);
  if (typed && !m.payload().empty()) bad(what + ": " + to_string(e) + " without deflate needs an empty payload");
  if (e == ModelEncoding::kFloat32 && typed) {
    if (m.mean32().size() != n || m.std32().size() != n || !m.mean64().empty() || !m.std64().empty()) {
      bad(what + ": FLOAT32_MEAN_STD needs mean32/std32 of " + std::to_string(n) + " values and empty mean64/std64");
    }
    mean.assign(m.mean32().begin(), m.mean32().end());
    sd.assign(m.std32().begin(), m.std32().end());
    return;
  }
  if (e == ModelEncoding::kFloat64 && typed) {
    if (m.mean64().size() != n || m.std64().size() != n || !m.mean32().empty() || !m.std32().empty()) {
      bad(what + ": FLOAT64_MEAN_STD needs mean64/std64 of " + std::to_string(n) + " values and empty mean32/std32");
    }
    mean = m.mean64();
    sd = m.std64();
    return;
  }
  if (!m.mean32().empty() || !m.std32().empty() || !m.mean64().empty() || !m.std64().empty())
    bad(what + ": " + to_string(coding) + " carries its values in payload: mean32/std32/mean64/std64 must be empty");
  const std::size_t w = bytes_per_value(e), expected = 2 * n * w;
  std::vector<std::uint8_t> bytes =
      coding.deflate ? std::vector<std::uint8_t>(stream.begin() + static_cast<std::ptrdiff_t>(at), stream.end()) : m.payload();
  if (bytes.size() != expected)
    bad(what + ": " + to_string(e) + " payload of " + std::to_string(bytes.size()) + " bytes, " + std::to_string(n) +
        " cells need " + std::to_string(expected));
  if (coding.deflate && difference_filtered(e)) {
    undo_difference_filter(bytes.data(), n);
    undo_difference_filter(bytes.data() + n, n);
  }
  mean_code.encoding = std_code.encoding = e;
  mean_code.bytes.assign(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n * w));
  std_code.bytes.assign(bytes.begin() + static_cast<std::ptrdiff_t>(n * w), bytes.end());
  if (quantized(e)) {
    mean_code.offset = m.mean_offset();
    mean_code.scale = m.mean_scale();
    std_code.offset = m.std_offset();
    std_code.scale = m.std_scale();
  }
  if (predictive(e)) {  // decoded on the map by the server's core (MissionServer::decode_codes)
    if (!std::isfinite(mean_code.scale) || mean_code.scale < 0 || !std::isfinite(std_code.scale) || std_code.scale < 0 ||
        mean_code.offset != 0.0 || std_code.offset != 0.0)
      bad(what + ": p8-delta needs finite scales >= 0 and offsets 0");
    for (const EncodedGrid* g : {&mean_code, &std_code})
      for (std::uint8_t b : g->bytes)
        if (b == 0) bad(what + ": p8-delta codes are 1..255, got 0");
    mean.clear();
    sd.clear();
    return;
  }
  try {
    mean = decode_grid(mean_code);
    sd = decode_grid(std_code);
  } catch (const std::invalid_argument& x) {
    bad(what + ": " + x.what());
  }
}
}  // namespace

aquafel_idl::ModelGrid to_idl(const ZoneModel& m, ModelCoding coding, std::uint64_t version, std::int64_t tick) {
  if (m.mean.size() != m.cells.size() || m.stddev.size() != m.cells.size()) {
    throw std::invalid_argument("to_idl(ZoneModel): cells, mean and stddev sizes differ");
  }
  for (const ModelLayer& l : m.extra)
    if (l.mean.size() != m.cells.size() || l.stddev.size() != m.cells.size())
      throw std::invalid_argument("to_idl(ZoneModel): a further parameter's grid does not match the cells");
  if (m.extra.size() > kMaxModelLayers)
    throw std::invalid_argument("to_idl(ZoneModel): more than " + std::to_string(kMaxModelLayers) + " further parameters");
  const ModelEncoding e = coding.encoding;
  if (m.relative != relative_encoding(e))
    throw std::invalid_argument(m.relative ? std::string("to_idl(ZoneModel): a relative (q8-delta, p8-delta) model cannot travel as ") + to_string(e)
                                           : std::string("to_idl(ZoneModel): ") + to_string(e) + " needs the zone node's relative model");
  aquafel_idl::ModelGrid o;
  o.zone(m.zone);
  o.version(version);
  o.tick(tick);
  o.learned(-1);
  o.refused(-1);
  o.drift_x(m.drift.x);
  o.drift_y(m.drift.y);
  o.clock(m.clock);
  o.drift_gain(m.drift_gain);
  o.current_x(m.current.x);
  o.current_y(m.current.y);
  o.current_gain(m.current_gain);
  if (m.current_profile.size() > kMaxDriftProfile)
    throw std::invalid_argument("to_idl(ZoneModel): a current profile of more than " + std::to_string(kMaxDriftProfile) + " points");
  o.current_profile(m.current_profile);
  o.cell_count(static_cast<std::int32_t>(m.cells.size()));
  if (!coding.deflate) o.cell_runs(encode_runs(m.cells));
  o.encoding(idl_encoding(e));
  o.deflated(coding.deflate);
  put_values(o, m.mean, m.stddev, m.mean_code, m.std_code, coding, &m.cells);
  for (const ModelLayer& l : m.extra) {
    aquafel_idl::ModelLayerGrid g;
    put_values(g, l.mean, l.stddev, l.mean_code, l.std_code, coding, nullptr);
    o.extra().push_back(std::move(g));
  }
  return o;
}

ModelEncoding encoding_of(const aquafel_idl::ModelGrid& m) {
  switch (m.encoding()) {
    case aquafel_idl::FLOAT32_MEAN_STD: return ModelEncoding::kFloat32;
    case aquafel_idl::FLOAT64_MEAN_STD: return ModelEncoding::kFloat64;
    case aquafel_idl::FLOAT16_MEAN_STD: return ModelEncoding::kFloat16;
    case aquafel_idl::Q8_MEAN_STD: return ModelEncoding::kQ8;
    case aquafel_idl::Q8_DELTA_MEAN_STD: return ModelEncoding::kQ8Delta;
    case aquafel_idl::P8_DELTA_MEAN_STD: return ModelEncoding::kP8Delta;
  }
  bad("ModelGrid: unknown encoding " + std::to_string(static_cast<unsigned>(m.encoding())));
}

ZoneModel from_idl(const aquafel_idl::ModelGrid& m) {
  if (m.cell_count() < 0) bad("ModelGrid: negative cell_count");
  if (m.cell_count() > kMaxModelCells)
    bad("ModelGrid: cell_count " + std::to_string(m.cell_count()) + " beyond " + std::to_string(kMaxModelCells));
  if (m.extra().size() > kMaxModelLayers)
    bad("ModelGrid: " + std::to_string(m.extra().size()) + " further parameters, at most " + std::to_string(kMaxModelLayers));
  ZoneModel o;
  o.zone = m.zone();
  if (!std::isfinite(m.drift_x()) || !std::isfinite(m.drift_y())) bad("ModelGrid: the drift is not finite");
  o.drift = {m.drift_x(), m.drift_y()};
  o.clock = std::isfinite(m.clock()) ? m.clock() : 0.0;
  o.drift_gain = std::isfinite(m.drift_gain()) ? m.drift_gain() : 0.0;
  if (!std::isfinite(m.current_x()) || !std::isfinite(m.current_y())) bad("ModelGrid: the current is not finite");
  o.current = {m.current_x(), m.current_y()};
  o.current_gain = std::isfinite(m.current_gain()) ? m.current_gain() : 0.0;
  if (m.current_profile().size() > kMaxDriftProfile)
    bad("ModelGrid: a current profile of " + std::to_string(m.current_profile().size()) + " points, at most " +
        std::to_string(kMaxDriftProfile));
  for (float g : m.current_profile())
    if (std::isnan(g)) bad("ModelGrid: the current profile holds NaN");
  o.current_profile = m.current_profile();
  const ModelEncoding e = encoding_of(m);
  // Deflated: the stream holds the cell runs, then the codes (at most 20 bytes per cell of runs).
  const std::size_t n = static_cast<std::size_t>(m.cell_count());
  const std::size_t codes = 2 * n * bytes_per_value(e);
  std::vector<std::uint8_t> stream;
  std::size_t at = 0;
  if (m.deflated()) {
    if (!m.cell_runs().empty()) bad("ModelGrid: a deflated grid carries its cell runs in the payload: cell_runs must be empty");
    stream = inflate_bytes(m.payload(), 10 + 20 * n + codes);
    o.cells = decode_runs(unpacked_runs(stream, at, n), m.cell_count());
  } else {
    o.cells = decode_runs(m.cell_runs(), m.cell_count());
  }
  o.coding = ModelCoding{e, m.deflated()};
  o.relative = relative_encoding(e);
  get_values(m, n, o.coding, stream, at, o.mean, o.stddev, o.mean_code, o.std_code, "ModelGrid");
  for (std::size_t k = 0; k < m.extra().size(); ++k) {
    const aquafel_idl::ModelLayerGrid& g = m.extra()[k];
    ModelLayer l;
    const std::vector<std::uint8_t> layer = m.deflated() ? inflate_bytes(g.payload(), codes) : std::vector<std::uint8_t>{};
    get_values(g, n, o.coding, layer, 0, l.mean, l.stddev, l.mean_code, l.std_code,
               "ModelGrid parameter " + std::to_string(k + 1));
    o.extra.push_back(std::move(l));
  }
  return o;
}

// ---- command, mission, status -----------------------------------------------------------------

aquafel_idl::Command to_idl(const Command& c) {
  aquafel_idl::Command o;
  o.tick(c.tick);
  switch (c.kind) {
    case CommandKind::kMove: o.kind(aquafel_idl::COMMAND_MOVE); break;
    case CommandKind::kSample: o.kind(aquafel_idl::COMMAND_SAMPLE); break;
    case CommandKind::kSwitch: o.kind(aquafel_idl::COMMAND_SWITCH); break;
    case CommandKind::kFinish: o.kind(aquafel_idl::COMMAND_FINISH); break;
    case CommandKind::kShutdown: o.kind(aquafel_idl::COMMAND_SHUTDOWN); break;
  }
  o.sample_vehicles(to_i32(c.sample_vehicles));
  o.count(c.count);
  o.attempt(c.attempt);
  o.lost_vehicles(to_i32(c.lost_vehicles));
  o.lost_nodes(to_i32(c.lost_nodes));
  o.server_zones(to_i32(c.server_zones));
  o.awaited_vehicles(to_i32(c.awaited_vehicles));
  o.awaited_nodes(to_i32(c.awaited_nodes));
  return o;
}

Command from_idl(const aquafel_idl::Command& c) {
  Command o;
  o.tick = c.tick();
  switch (c.kind()) {
    case aquafel_idl::COMMAND_MOVE: o.kind = CommandKind::kMove; break;
    case aquafel_idl::COMMAND_SAMPLE: o.kind = CommandKind::kSample; break;
    case aquafel_idl::COMMAND_SWITCH: o.kind = CommandKind::kSwitch; break;
    case aquafel_idl::COMMAND_FINISH: o.kind = CommandKind::kFinish; break;
    case aquafel_idl::COMMAND_SHUTDOWN: o.kind = CommandKind::kShutdown; break;
    default: bad("Command: unknown kind " + std::to_string(static_cast<unsigned>(c.kind())));
  }
  o.sample_vehicles = from_i32(c.sample_vehicles());
  o.count = c.count();
  o.attempt = c.attempt();
  o.lost_vehicles = from_i32(c.lost_vehicles());
  o.lost_nodes = from_i32(c.lost_nodes());
  o.server_zones = from_i32(c.server_zones());
  o.awaited_vehicles = from_i32(c.awaited_vehicles());
  o.awaited_nodes = from_i32(c.awaited_nodes());
  return o;
}

// ---- session: hello, welcome, heartbeat, bye, acks, exploration data ---------------------------

aquafel_idl::RoleKind to_idl(RoleKind r) {
  switch (r) {
    case RoleKind::kServer: return aquafel_idl::ROLE_SERVER;
    case RoleKind::kNode: return aquafel_idl::ROLE_NODE;
    case RoleKind::kVehicle: return aquafel_idl::ROLE_VEHICLE;
  }
  return aquafel_idl::ROLE_SERVER;
}

RoleKind from_idl(aquafel_idl::RoleKind r) {
  switch (r) {
    case aquafel_idl::ROLE_SERVER: return RoleKind::kServer;
    case aquafel_idl::ROLE_NODE: return RoleKind::kNode;
    case aquafel_idl::ROLE_VEHICLE: return RoleKind::kVehicle;
  }
  bad("unknown role kind " + std::to_string(static_cast<unsigned>(r)));
}

namespace {
template <class Idl>
Address address_of(const Idl& m) {
  if (m.id() < 0) bad("negative role id " + std::to_string(m.id()));
  return {from_idl(m.role()), m.id()};
}
template <class Idl>
Idl with_address(const Address& a, std::uint32_t boot) {
  Idl o;
  o.role(to_idl(a.role));
  o.id(a.id);
  o.boot(boot);
  return o;
}
}  // namespace

aquafel_idl::Hello to_idl(const Hello& m) { return with_address<aquafel_idl::Hello>(m.from, m.boot); }
Hello from_idl(const aquafel_idl::Hello& m) { return {address_of(m), m.boot()}; }
aquafel_idl::Heartbeat to_idl(const Heartbeat& m) { return with_address<aquafel_idl::Heartbeat>(m.from, m.boot); }
Heartbeat from_idl(const aquafel_idl::Heartbeat& m) { return {address_of(m), m.boot()}; }
aquafel_idl::Bye to_idl(const Bye& m) { return with_address<aquafel_idl::Bye>(m.from, m.boot); }
Bye from_idl(const aquafel_idl::Bye& m) { return {address_of(m), m.boot()}; }

aquafel_idl::Welcome to_idl(const Welcome& m) {
  aquafel_idl::Welcome o;
  o.to_role(to_idl(m.to.role));
  o.to_id(m.to.id);
  o.boot(m.boot);
  o.server_boot(m.server_boot);
  o.tick(m.tick);
  o.exploiting(m.exploiting);
  o.has_state(m.has_state);
  o.state(to_idl(m.state));
  o.server_zones(to_i32(m.server_zones));
  return o;
}

Welcome from_idl(const aquafel_idl::Welcome& m) {
  Welcome o;
  if (m.to_id() < 0) bad("Welcome: negative id");
  o.to = {from_idl(m.to_role()), m.to_id()};
  o.boot = m.boot();
  o.server_boot = m.server_boot();
  o.tick = m.tick();
  o.exploiting = m.exploiting();
  o.has_state = m.has_state();
  if (o.has_state) o.state = from_idl(m.state());
  o.server_zones = from_i32(m.server_zones());
  return o;
}

aquafel_idl::SampleAck to_idl(const SampleAck& m) {
  aquafel_idl::SampleAck o;
  o.vehicle(m.vehicle);
  o.learner(m.learner);
  o.boot(m.boot);
  o.seqs(std::vector<uint64_t>(m.seqs.begin(), m.seqs.end()));
  return o;
}

SampleAck from_idl(const aquafel_idl::SampleAck& m) {
  SampleAck o;
  o.vehicle = m.vehicle();
  o.learner = m.learner();
  o.boot = m.boot();
  o.seqs.assign(m.seqs().begin(), m.seqs().end());
  return o;
}

aquafel_idl::ExplorationData to_idl(const ExplorationData& m) {
  aquafel_idl::ExplorationData o;
  o.zone(m.zone);
  o.tick(m.tick);
  o.samples().reserve(m.samples.size());
  for (const Sample& s : m.samples) o.samples().push_back(to_idl(s, -1));
  return o;
}

ExplorationData from_idl(const aquafel_idl::ExplorationData& m) {
  ExplorationData o;
  if (m.zone() < ExplorationData::kEveryZone) bad("ExplorationData: zone below -1 (every zone)");
  o.zone = m.zone();
  o.tick = m.tick();
  o.samples.reserve(m.samples().size());
  for (const auto& s : m.samples()) o.samples.push_back(from_idl(s));
  return o;
}

aquafel_idl::Mission to_idl(const MissionInfo& m) {
  aquafel_idl::Mission o;
  o.scenario(m.scenario);
  o.digest(m.digest);
  o.map_name(m.map);
  o.width(m.width);
  o.height(m.height);
  o.vehicles(m.vehicles);
  o.planner(to_string(m.planner));
  o.profile(to_string(m.profile));
  switch (m.phase) {
    case Phase::kExploration: o.phase(aquafel_idl::PHASE_EXPLORATION); break;
    case Phase::kExploitation: o.phase(aquafel_idl::PHASE_EXPLOITATION); break;
    case Phase::kDone: o.phase(aquafel_idl::PHASE_DONE); break;
  }
  o.seed(m.seed);
  o.lockstep(m.lockstep);
  o.tick(m.tick);
  return o;
}

MissionInfo from_idl(const aquafel_idl::Mission& m) {
  MissionInfo o;
  o.scenario = m.scenario();
  o.digest = m.digest();
  o.map = m.map_name();
  o.width = m.width();
  o.height = m.height();
  o.vehicles = m.vehicles();
  if (!parse_planner(m.planner(), &o.planner)) bad("Mission: unknown planner '" + m.planner() + "'");
  if (!parse_profile(m.profile(), &o.profile)) bad("Mission: unknown profile '" + m.profile() + "'");
  switch (m.phase()) {
    case aquafel_idl::PHASE_EXPLORATION: o.phase = Phase::kExploration; break;
    case aquafel_idl::PHASE_EXPLOITATION: o.phase = Phase::kExploitation; break;
    case aquafel_idl::PHASE_DONE: o.phase = Phase::kDone; break;
    default: bad("Mission: unknown phase " + std::to_string(static_cast<unsigned>(m.phase())));
  }
  o.seed = m.seed();
  o.lockstep = m.lockstep();
  o.tick = m.tick();
  return o;
}

aquafel_idl::Status to_idl(const RoleStatus& s) {
  aquafel_idl::Status o;
  o.role(s.role);
  o.id(s.id);
  o.tick(s.tick);
  o.counters().reserve(s.counters.size());
  for (const auto& [name, value] : s.counters) {
    aquafel_idl::Counter c;
    c.name(name);
    c.value(value);
    o.counters().push_back(std::move(c));
  }
  o.text(s.text);
  return o;
}

RoleStatus from_idl(const aquafel_idl::Status& s) {
  RoleStatus o;
  o.role = s.role();
  o.id = s.id();
  o.tick = s.tick();
  o.counters.reserve(s.counters().size());
  for (const auto& c : s.counters()) o.counters.emplace_back(c.name(), c.value());
  o.text = s.text();
  return o;
}

}  // namespace aquafel::dds
