#pragma once
/// DDS Security of a participant: the files of one identity of the fleet's PKI (aquafel-pki),
/// and their check before Fast DDS sees them (Fast DDS only says "init failed"). Light header:
/// no Fast DDS or OpenSSL includes.
///
/// A PKI folder (aquafel-pki init DIR) holds:
///   DIR/ca/identity_ca.pem, DIR/ca/permissions_ca.pem   the two CAs (separate: CVE-2023-24010)
///   DIR/governance.p7s                                  signed governance (the domain's rules)
///   DIR/identities/<tag>/{cert.pem,key.pem,permissions.p7s}  one identity, tag = server,
///                                                       node-K, vehicle-N or monitor
/// (and the CA keys in DIR/ca/*.key, which a role never needs: a boat's copy has none).
#include <string>
#include <vector>

namespace aquafel::dds {

struct SecurityOptions {
  bool enabled = false;
  std::string identity_ca;     ///< PEM
  std::string certificate;     ///< PEM, signed by identity_ca
  std::string private_key;     ///< PEM
  std::string permissions_ca;  ///< PEM
  std::string governance;      ///< S/MIME signed by permissions_ca
  std::string permissions;     ///< S/MIME signed by permissions_ca
  /// The partition this participant writes in ("server", "zone.K", "vehicle.N"; "" = monitor,
  /// writes nothing). DDS access control grants each identity its own partition only; readers
  /// see every partition and learn from it who wrote a sample.
  std::string partition;
};

/// The identity `tag` of the PKI folder `dir` (paths made absolute; nothing checked yet).
SecurityOptions pki_identity(const std::string& dir, const std::string& tag);
/// The tag of a role's identity: "server", "node-2", "vehicle-7", "monitor".
std::string identity_tag(const std::string& role, int id);
/// The partition an identity writes in: "server", "zone.K", "vehicle.N"; "" for the monitor.
std::string identity_partition(const std::string& tag);

/// Every problem of the files, each naming the file and why (missing, unreadable, not yet or
/// no longer valid, not signed by its CA, key not matching the certificate, permissions for
/// another subject, the same CA for identities and permissions); empty = usable.
std::vector<std::string> check_security(const SecurityOptions& o);

/// The certificate's subject in RFC 2253 order ("CN=vehicle-2,O=...,C=..."); throws if unreadable.
std::string certificate_subject(const std::string& pem_file);

}  // namespace aquafel::dds
