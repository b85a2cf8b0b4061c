#include "aquafel/core/codec.hpp"

namespace aquafel::codec {

void Writer::put(const Sample& s) {
  put<std::int32_t>(s.vehicle);
  put(s.boot);
  put(s.seq);
  put(s.tick);
  put(s.position.x);
  put(s.position.y);
  put(s.value);
  put(s.clock);
  put_vector(s.extra);
}

void Writer::put(const VehicleState& s) {
  put<std::int32_t>(s.vehicle);
  put(s.tick);
  put(s.position.x);
  put(s.position.y);
  put(s.velocity.x);
  put(s.velocity.y);
  put(s.reading);
  put(s.distance);
  put(s.pbest.x);
  put(s.pbest.y);
  put(s.pbest_value);
  put<std::uint8_t>(s.done);
  put<std::int32_t>(s.zone);
}

void Writer::put(const FitReport& r) {
  put<std::int32_t>(r.learner);
  put_vector(r.vehicles);
  put_vector(r.length_scales);
  put<std::int32_t>(r.fits);
  put<std::int64_t>(r.total);
  put<std::int64_t>(r.refused);
}

Sample Reader::sample() {
  Sample s;
  s.vehicle = get<std::int32_t>("sample.vehicle");
  s.boot = get<std::uint32_t>("sample.boot");
  s.seq = get<std::uint64_t>("sample.seq");
  s.tick = get<std::int64_t>("sample.tick");
  s.position.x = get<double>("sample.x");
  s.position.y = get<double>("sample.y");
  s.value = get<double>("sample.value");
  s.clock = get<double>("sample.clock");
  s.extra = get_vector<double>("sample.extra");
  return s;
}

VehicleState Reader::state() {
  VehicleState s;
  s.vehicle = get<std::int32_t>("state.vehicle");
  s.tick = get<std::int64_t>("state.tick");
  s.position.x = get<double>("state.x");
  s.position.y = get<double>("state.y");
  s.velocity.x = get<double>("state.vx");
  s.velocity.y = get<double>("state.vy");
  s.reading = get<double>("state.reading");
  s.distance = get<double>("state.distance");
  s.pbest.x = get<double>("state.pbest_x");
  s.pbest.y = get<double>("state.pbest_y");
  s.pbest_value = get<double>("state.pbest_value");
  s.done = get<std::uint8_t>("state.done") != 0;
  s.zone = get<std::int32_t>("state.zone");
  return s;
}

FitReport Reader::report() {
  FitReport r;
  r.learner = get<std::int32_t>("report.learner");
  r.vehicles = get_vector<int>("report.vehicles");
  r.length_scales = get_vector<double>("report.length_scales");
  r.fits = get<std::int32_t>("report.fits");
  r.total = get<std::int64_t>("report.total");
  r.refused = get<std::int64_t>("report.refused");
  return r;
}

}  // namespace aquafel::codec
