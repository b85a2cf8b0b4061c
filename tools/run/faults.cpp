#include "run/faults.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aquafel::tools {
namespace {
double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
}  // namespace

FaultScript::FaultScript(std::vector<io::FaultSpec> faults, std::function<int(const Address&)> index_of,
                         IsolatedNetwork* net, std::string progress_path)
    : index_of_(std::move(index_of)), net_(net), progress_path_(std::move(progress_path)), unix0_(unix_now()) {
  for (auto& f : faults) {
    if (f.needs_isolation() && !net_)
      throw std::runtime_error("fault " + f.text + " needs --isolate (loss and partitions are nftables rules in "
                               "the runner's network namespaces)");
    faults_.push_back({std::move(f)});
  }
}

double FaultScript::progress() {
  namespace fs = std::filesystem;
  std::ifstream in(progress_path_);
  if (!in) return progress_;
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    progress_ = nlohmann::json::parse(ss.str()).at("fraction").get<double>();
  } catch (const std::exception&) {
    // being replaced: keep the last value
  }
  return progress_;
}

void FaultScript::tick(ProcessControl& control, double elapsed) {
  if (faults_.empty()) return;
  if (elapsed - progress_read_ >= 0.05) {
    progress();
    progress_read_ = elapsed;
  }
  for (Applied& a : faults_) {
    if (a.finished) continue;
    const io::FaultSpec& f = a.spec;
    if (a.at_s < 0) {
      const bool due = f.kind == io::FaultSpec::Kind::kLoss ||
                       (f.at_s >= 0 ? elapsed >= f.at_s : (f.at >= 0 && progress_ >= f.at));
      if (!due) continue;
      a.at_s = elapsed;
      a.at_unix = unix0_ + elapsed;
      std::fprintf(stderr, "aquafel-run: fault %s at %.2f s (mission %.0f %%)\n", f.text.c_str(), elapsed,
                   100.0 * progress_);
      switch (f.kind) {
        case io::FaultSpec::Kind::kKill:
          control.kill(index_of_(f.target));
          killed_.insert(index_of_(f.target));
          break;
        case io::FaultSpec::Kind::kLoss: net_->set_loss(f.loss); break;
        case io::FaultSpec::Kind::kPartition: net_->partition(index_of_(f.target), true); break;
        case io::FaultSpec::Kind::kRate: break;  // shaped by the runner before the first process starts
      }
      if (f.kind == io::FaultSpec::Kind::kLoss) a.finished = true;
      if (f.kind == io::FaultSpec::Kind::kKill && f.restart_after_s < 0) a.finished = true;
      continue;
    }
    if (f.kind == io::FaultSpec::Kind::kKill && elapsed >= a.at_s + f.restart_after_s) {
      const int i = index_of_(f.target);
      if (control.running(i)) continue;  // not reaped yet
      control.restart(i);
      killed_.erase(i);
      a.restart_s = elapsed;
      a.finished = true;
      std::fprintf(stderr, "aquafel-run: restarted %s at %.2f s\n", to_string(f.target).c_str(), elapsed);
    } else if (f.kind == io::FaultSpec::Kind::kPartition && elapsed >= a.at_s + f.for_s) {
      net_->partition(index_of_(f.target), false);
      a.heal_s = elapsed;
      a.finished = true;
      std::fprintf(stderr, "aquafel-run: partition of %s healed at %.2f s\n", to_string(f.target).c_str(), elapsed);
    }
  }
}

nlohmann::json FaultScript::report(const RunResult& r, const std::vector<FailsafeLog>& failsafe) const {
  nlohmann::json out = nlohmann::json::array();
  for (const Applied& a : faults_) {
    nlohmann::json j = {{"spec", a.spec.text}, {"at_s", nullptr}, {"detected_after_s", nullptr},
                        {"recovered_after_s", nullptr}};
    if (a.at_s < 0) {
      j["note"] = "not applied (the mission ended first)";
      out.push_back(j);
      continue;
    }
    j["at_s"] = a.at_s;
    auto first = [&](std::initializer_list<const char*> whats) -> double {
      for (const PeerEvent& e : r.events) {
        if (e.peer != a.spec.target || e.detected + 1e-3 < a.at_unix) continue;
        for (const char* w : whats)
          if (e.what == w) return e.detected - a.at_unix;
      }
      return -1.0;
    };
    if (a.spec.kind == io::FaultSpec::Kind::kKill || a.spec.kind == io::FaultSpec::Kind::kPartition) {
      const double lost = first({"lost"});
      if (lost >= 0) j["detected_after_s"] = lost;
      double rec = -1.0;
      if (a.spec.kind == io::FaultSpec::Kind::kPartition && a.spec.target.role == RoleKind::kServer)
        rec = a.heal_s >= 0 ? a.heal_s - a.at_s : -1.0;
      else if (a.spec.target.role == RoleKind::kServer) rec = first({"resumed from the journal"});
      else if (a.spec.kind == io::FaultSpec::Kind::kKill)
        rec = a.spec.restart_after_s >= 0 ? first({"restarted", "back"}) : first({"zone taken over by the server"});
      else rec = lost >= 0 ? first({"back"}) : a.heal_s - a.at_s;
      if (rec >= 0) j["recovered_after_s"] = rec;
    }
    if (a.restart_s >= 0) j["restarted_at_s"] = a.restart_s;
    if (a.heal_s >= 0) {
      j["healed_at_s"] = a.heal_s;
      // Guidance after the heal: of the vehicles holding when the partition ended, the last one
      // to have guidance again (null when none was holding).
      const double heal_unix = a.at_unix + (a.heal_s - a.at_s);
      double worst = -1.0;
      int holding = 0;
      for (const FailsafeLog& record : failsafe) {
        bool held = false;
        double resumed = -1.0;
        for (const auto& [t, hold] : record) {
          if (t <= heal_unix) held = hold;
          else if (held && !hold && resumed < 0) resumed = t;
        }
        if (!held) continue;
        ++holding;
        worst = std::max(worst, resumed < 0 ? 1e9 : resumed - heal_unix);
      }
      j["vehicles_holding_at_heal"] = holding;
      if (holding > 0) j["guidance_resumed_after_heal_s"] = worst >= 1e9 ? nlohmann::json(nullptr) : nlohmann::json(worst);
    }
    out.push_back(j);
  }
  return out;
}

}  // namespace aquafel::tools
