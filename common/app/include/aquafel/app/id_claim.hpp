#pragma once
/// Joining a mission without a fixed id (`--id auto`, e.g. scaled containers): the process
/// claims an id from the server over the status topic with a random token and keeps claiming
/// (best effort) until the server answers; the server hands out ids in claim order.
#include <map>
#include <memory>
#include <string>

#include "aquafel/app/role_options.hpp"
#include "aquafel/dds/participant.hpp"

namespace aquafel::app {

/// Claims an id for `role` ("vehicle" or "node"); throws std::runtime_error on timeout or when
/// the server answers that every id is taken.
/// `--id auto`: with DDS security, the id of the PKI's one identity of `role`, else (several,
/// or security off) an id claimed from the server (claim_id); throws when the PKI has none.
int auto_id(const RoleOptions& o, const io::Scenario& s, const std::string& role);
int claim_id(const RoleOptions& options, const io::Scenario& scenario, const std::string& role);

/// The server's side: answers claims, ids 0..slots-1 per role in claim order.
class IdBroker {
 public:
  IdBroker(const dds::Participant& participant, int vehicles, int nodes);
  ~IdBroker();
  /// Answers the claims received so far (call while waiting for the fleet to join).
  void serve();
  int assigned(const std::string& role) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aquafel::app
