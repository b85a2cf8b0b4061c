#pragma once
/// The vehicle's guidance failsafe (real time): when the latest guidance is older than the
/// timeout the vehicle holds position and keeps sampling into its local store; it resumes when
/// guidance arrives again. Time is mission seconds, given by the caller.
namespace aquafel {

class GuidanceWatchdog {
 public:
  enum class State { kWaiting, kNormal, kHolding };
  explicit GuidanceWatchdog(double timeout_s) : timeout_s_(timeout_s) {}
  /// Guidance arrived at `now`.
  void on_guidance(double now) {
    last_ = now;
    if (state_ != State::kNormal) {
      if (state_ == State::kHolding) ++recoveries_;
      state_ = State::kNormal;
    }
  }
  /// The state at `now` (kHolding once the guidance is older than the timeout).
  State update(double now) {
    if (state_ == State::kNormal && now - last_ > timeout_s_) {
      state_ = State::kHolding;
      ++trips_;
    }
    return state_;
  }
  State state() const { return state_; }
  double age(double now) const { return now - last_; }
  int trips() const { return trips_; }
  int recoveries() const { return recoveries_; }

 private:
  double timeout_s_;
  double last_ = 0.0;
  State state_ = State::kWaiting;
  int trips_ = 0, recoveries_ = 0;
};

}  // namespace aquafel
