#include "aquafel/app/id_claim.hpp"

#include <chrono>
#include <random>
#include <stdexcept>
#include <thread>

#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"

namespace aquafel::app {
namespace idl = aquafel_idl;

int auto_id(const RoleOptions& o, const io::Scenario& s, const std::string& role) {
  if (!s.dds.security) return claim_id(o, s, role);
  const auto ids = pki_role_ids(o, role);
  if (ids.empty())
    throw std::invalid_argument("--id auto: the PKI " + role_pki_dir(o) + " holds no " + role +
                                " identity (aquafel-pki issue DIR " + role + "/N, or aquafel-pki export)");
  return ids.size() == 1 ? ids.front() : claim_id(o, s, role);
}

int claim_id(const RoleOptions& o, const io::Scenario& s, const std::string& role) {
  // Secured: the claim is written with the PKI's first identity of the role (the fleet's PKI,
  // mounted into every scaled container, holds them all); the id's own identity is used then.
  dds::SecurityOptions sec;
  if (s.dds.security) {
    const auto ids = pki_role_ids(o, role);
    if (!ids.empty()) sec = role_security(o, s, role, ids.front());
  }
  dds::Participant p(role_domain(o, s), "aquafel-claim-" + role, role_transport(o, s), sec);
  dds::Writer<idl::Status> w(p);
  dds::Reader<idl::Status> r(p);
  std::random_device rd;
  const int token = static_cast<int>(rd() & 0x3fffffff) + 1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
  std::vector<idl::Status> in;
  while (std::chrono::steady_clock::now() < deadline) {
    dds::RoleStatus claim;
    claim.role = "claim-" + role;
    claim.id = token;
    w.write(dds::to_idl(claim));
    // One claim per 300 ms: the reader also takes this claim (the participant hears its own
    // writer) and the answers to other claimants, so a wait that ended on those would repeat the
    // claim at once and flood the topic (about 10 000 claims and answers in a container start).
    const auto next = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
    for (auto now = std::chrono::steady_clock::now(); now < next; now = std::chrono::steady_clock::now()) {
      r.wait(std::chrono::duration_cast<std::chrono::milliseconds>(next - now) + std::chrono::milliseconds(1));
      in.clear();
      r.take(in);
      for (const auto& m : in)
        if (m.role() == "assign-" + role && m.id() == token) {
          const int id = std::stoi(m.text());
          if (id < 0) throw std::runtime_error("the server has no free " + role + " id (the fleet is complete)");
          return id;
        }
    }
  }
  throw std::runtime_error("no server answered the " + role + " id claim");
}

struct IdBroker::Impl {
  dds::Writer<idl::Status> w;
  dds::Reader<idl::Status> r;
  std::map<std::string, int> slots;
  std::map<std::string, std::map<int, int>> given;  ///< role -> token -> id
  Impl(const dds::Participant& p, int vehicles, int nodes) : w(p), r(p) {
    slots["vehicle"] = vehicles;
    slots["node"] = nodes;
  }
};

IdBroker::IdBroker(const dds::Participant& p, int vehicles, int nodes)
    : impl_(std::make_unique<Impl>(p, vehicles, nodes)) {}
IdBroker::~IdBroker() = default;

void IdBroker::serve() {
  std::vector<idl::Status> in;
  impl_->r.take(in);
  for (const auto& m : in) {
    if (m.role().rfind("claim-", 0) != 0) continue;
    const std::string role = m.role().substr(6);
    if (!impl_->slots.count(role)) continue;
    auto& g = impl_->given[role];
    auto it = g.find(m.id());
    if (it == g.end()) {
      const int next = static_cast<int>(g.size());
      it = g.emplace(m.id(), next < impl_->slots[role] ? next : -1).first;
    }
    dds::RoleStatus a;
    a.role = "assign-" + role;
    a.id = m.id();
    a.text = std::to_string(it->second);
    impl_->w.write(dds::to_idl(a));
  }
}

int IdBroker::assigned(const std::string& role) const {
  auto it = impl_->given.find(role);
  return it == impl_->given.end() ? 0 : static_cast<int>(it->second.size());
}

}  // namespace aquafel::app
