// DDS Security on loopback with real certificates from aquafel-pki: secured participants of one
// fleet match and their readers learn each sample's writer partition; a participant without
// certificates, or with another fleet's, never matches; access control keeps an identity to its
// own partition and topics; bad files are named before Fast DDS sees them. Domains 80-85.
#include <gtest/gtest.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "aquafel/dds/bus.hpp"
#include "aquafel/dds/convert.hpp"
#include "aquafel/dds/endpoint.hpp"
#include "aquafel/dds/participant.hpp"
#include "aquafel/dds/security.hpp"

namespace aquafel::dds {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr auto kDiscovery = 10s;
constexpr auto kNoMatch = 4s;  // a secured match on loopback takes well under a second

std::string g_fleet, g_other;

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class DdsSecurity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    set_intraprocess_delivery(false);
    const fs::path base = fs::temp_directory_path() / ("aquafel-sec-" + std::to_string(getpid()));
    fs::remove_all(base);
    g_fleet = (base / "fleet").string();
    g_other = (base / "other").string();
    ASSERT_EQ(sh(std::string(AQUAFEL_PKI_EXE) + " init " + g_fleet + " --vehicles 3 --nodes 1 > /dev/null"), 0);
    ASSERT_EQ(sh(std::string(AQUAFEL_PKI_EXE) + " init " + g_other + " --vehicles 3 --nodes 1 > /dev/null"), 0);
  }
  // The two fleets (CA keys included) go with the suite: nothing of them is left in /tmp.
  static void TearDownTestSuite() { fs::remove_all(fs::path(g_fleet).parent_path()); }
};

Sample sample(int vehicle) {
  Sample s;
  s.vehicle = vehicle;
  s.boot = 1;
  s.seq = 1;
  s.position = {10.5, 20.5};
  s.value = 0.25;
  return s;
}

TEST_F(DdsSecurity, OneFleetMatchesAndTheReaderKnowsWhoWrote) {
  Participant server(80, "server", {}, pki_identity(g_fleet, "server"));
  Participant vehicle(80, "vehicle-2", {}, pki_identity(g_fleet, "vehicle-2"));
  ASSERT_TRUE(server.secured());
  DdsPort port(server, {RoleKind::kServer, 0});
  Writer<aquafel_idl::Sample> w(vehicle);
  ASSERT_TRUE(w.wait_for_readers(1, kDiscovery));
  ASSERT_TRUE(w.write(to_idl(sample(2), -1)));
  Message m;
  Origin o;
  ASSERT_TRUE(port.receive(port.now() + 10, m, o));
  ASSERT_TRUE(std::holds_alternative<SampleMsg>(m));
  EXPECT_EQ(o.kind, Origin::Kind::kKnown);
  EXPECT_EQ(o.who, (Address{RoleKind::kVehicle, 2}));
  EXPECT_EQ(check_origin(m, o), "");
  // The same identity claiming to be vehicle 0 is told apart by the core.
  ASSERT_TRUE(w.write(to_idl(sample(0), -1)));
  ASSERT_TRUE(port.receive(port.now() + 10, m, o));
  EXPECT_EQ(check_origin(m, o), reason::kIdentityMismatch);
}

TEST_F(DdsSecurity, WithoutCertificatesNothingMatches) {
  Participant server(81, "server", {}, pki_identity(g_fleet, "server"));
  Participant plain(81, "plain");
  Reader<aquafel_idl::Sample> r(server);
  Writer<aquafel_idl::Sample> w(plain);
  Writer<aquafel_idl::Command> cmd(server);
  Reader<aquafel_idl::Command> eavesdrop(plain);
  EXPECT_FALSE(w.wait_for_readers(1, kNoMatch));
  EXPECT_EQ(r.matched(), 0u);
  EXPECT_EQ(cmd.matched(), 0u);
  EXPECT_EQ(eavesdrop.matched(), 0u);
}

TEST_F(DdsSecurity, AnotherFleetsPkiNeverMatches) {
  Participant server(82, "server", {}, pki_identity(g_fleet, "server"));
  Participant stranger(82, "vehicle-0", {}, pki_identity(g_other, "vehicle-0"));
  Reader<aquafel_idl::Sample> r(server);
  Writer<aquafel_idl::Sample> w(stranger);
  Writer<aquafel_idl::Command> cmd(server);
  Reader<aquafel_idl::Command> eavesdrop(stranger);
  EXPECT_FALSE(w.wait_for_readers(1, kNoMatch));
  EXPECT_EQ(r.matched(), 0u);
  EXPECT_EQ(eavesdrop.matched(), 0u);
}

// `create` throws when Fast DDS refuses the local endpoint; otherwise it must not match.
template <class Make>
void expect_denied(Make make, const Reader<aquafel_idl::Sample>* reader = nullptr) {
  try {
    auto w = make();
    EXPECT_FALSE(w->wait_for_readers(1, kNoMatch)) << "access control let it match";
    if (reader) {
      EXPECT_EQ(reader->matched(), 0u);
    }
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("create_datawriter"), std::string::npos) << e.what();
  }
}

TEST_F(DdsSecurity, AccessControlKeepsAnIdentityToItsPartitionAndTopics) {
  Participant server(83, "server", {}, pki_identity(g_fleet, "server"));
  Reader<aquafel_idl::Sample> r(server);
  Reader<aquafel_idl::Command> commands(server);
  SecurityOptions forged = pki_identity(g_fleet, "vehicle-2");
  forged.partition = "vehicle.0";  // an identity trying to write in another vehicle's partition
  Participant liar(83, "vehicle-2-as-0", {}, forged);
  expect_denied([&] { return std::make_unique<Writer<aquafel_idl::Sample>>(liar); }, &r);
  Participant vehicle(83, "vehicle-1", {}, pki_identity(g_fleet, "vehicle-1"));
  expect_denied([&] { return std::make_unique<Writer<aquafel_idl::Command>>(vehicle); });  // only the server commands
  Participant monitor(83, "monitor", {}, pki_identity(g_fleet, "monitor"));
  expect_denied([&] { return std::make_unique<Writer<aquafel_idl::Sample>>(monitor); }, &r);  // read-only
  Reader<aquafel_idl::Command> watch(monitor);  // but it may read
  Writer<aquafel_idl::Command> cmd(server);
  EXPECT_TRUE(watch.wait_for_writers(1, kDiscovery));
}

// vehicle-1's key certified by the fleet's identity CA for two days that ended yesterday.
std::string expired_certificate(const SecurityOptions& o, const std::string& dir) {
  auto read_key = [](const std::string& path) {
    BIO* b = BIO_new_file(path.c_str(), "r");
    EVP_PKEY* k = PEM_read_bio_PrivateKey(b, nullptr, nullptr, nullptr);
    BIO_free(b);
    return k;
  };
  BIO* b = BIO_new_file(o.identity_ca.c_str(), "r");
  X509* ca = PEM_read_bio_X509(b, nullptr, nullptr, nullptr);
  BIO_free(b);
  b = BIO_new_file(o.certificate.c_str(), "r");
  X509* own = PEM_read_bio_X509(b, nullptr, nullptr, nullptr);
  BIO_free(b);
  EVP_PKEY* ca_key = read_key(fs::path(o.identity_ca).replace_extension(".key").string());
  EVP_PKEY* key = read_key(o.private_key);
  X509* x = X509_new();
  X509_set_version(x, 2);
  ASN1_INTEGER_set(X509_get_serialNumber(x), 4242);
  X509_gmtime_adj(X509_getm_notBefore(x), -3 * 86400L);
  X509_gmtime_adj(X509_getm_notAfter(x), -1 * 86400L);
  X509_set_subject_name(x, X509_get_subject_name(own));
  X509_set_issuer_name(x, X509_get_subject_name(ca));
  X509_set_pubkey(x, key);
  X509_sign(x, ca_key, EVP_sha256());
  const std::string path = dir + "/expired_cert.pem";
  b = BIO_new_file(path.c_str(), "w");
  PEM_write_bio_X509(b, x);
  BIO_free(b);
  X509_free(x);
  X509_free(own);
  X509_free(ca);
  EVP_PKEY_free(key);
  EVP_PKEY_free(ca_key);
  return path;
}

std::string problems(const SecurityOptions& o) {
  std::string s;
  for (const auto& p : check_security(o)) s += p + "\n";
  return s;
}

TEST_F(DdsSecurity, BadFilesAreNamedWithTheReason) {
  EXPECT_EQ(problems(pki_identity(g_fleet, "vehicle-1")), "");
  SecurityOptions o = pki_identity(g_fleet, "vehicle-1");
  o.certificate = g_fleet + "/identities/vehicle-1/nothing.pem";
  EXPECT_NE(problems(o).find(o.certificate + ": missing"), std::string::npos) << problems(o);
  o = pki_identity(g_fleet, "vehicle-1");
  o.permissions = g_fleet + "/identities/vehicle-2/permissions.p7s";  // another subject's grant
  EXPECT_NE(problems(o).find("granted to 'CN=vehicle-2"), std::string::npos) << problems(o);
  o = pki_identity(g_fleet, "vehicle-1");
  o.certificate = g_other + "/identities/vehicle-1/cert.pem";
  o.private_key = g_other + "/identities/vehicle-1/key.pem";
  EXPECT_NE(problems(o).find("not signed by the identity CA"), std::string::npos) << problems(o);
  o = pki_identity(g_fleet, "vehicle-1");
  o.governance = g_other + "/governance.p7s";
  EXPECT_NE(problems(o).find("not signed by the permissions CA"), std::string::npos) << problems(o);
  o = pki_identity(g_fleet, "vehicle-1");
  o.private_key = g_fleet + "/identities/vehicle-2/key.pem";
  EXPECT_NE(problems(o).find("does not belong to the certificate"), std::string::npos) << problems(o);
  o = pki_identity(g_fleet, "vehicle-1");
  o.permissions_ca = o.identity_ca;
  EXPECT_NE(problems(o).find("same certificate"), std::string::npos) << problems(o);
  // Permissions whose validity ended, signed by the right CA: the dates are checked too.
  const std::string dir = g_fleet + "/expired";
  fs::create_directories(dir);
  std::ifstream in(g_fleet + "/identities/vehicle-1/permissions.xml");
  std::stringstream x;
  x << in.rdbuf();
  std::string xml = x.str();
  const auto a = xml.find("<not_after>") + 11;
  xml.replace(a, xml.find("</not_after>") - a, "2020-01-01T00:00:00");
  const auto b = xml.find("<not_before>") + 12;
  xml.replace(b, xml.find("</not_before>") - b, "2019-01-01T00:00:00");
  std::ofstream(dir + "/permissions.xml") << xml;
  ASSERT_EQ(sh("openssl smime -sign -text -in " + dir + "/permissions.xml -out " + dir + "/permissions.p7s -signer " +
               g_fleet + "/ca/permissions_ca.pem -inkey " + g_fleet + "/ca/permissions_ca.key"),
            0);
  o = pki_identity(g_fleet, "vehicle-1");
  o.permissions = dir + "/permissions.p7s";
  EXPECT_NE(problems(o).find("expired on 2020-01-01T00:00:00"), std::string::npos) << problems(o);
  // A certificate of the fleet's CA whose validity ended.
  o = pki_identity(g_fleet, "vehicle-1");
  o.certificate = expired_certificate(o, dir);
  EXPECT_NE(problems(o).find(o.certificate + ": expired on"), std::string::npos) << problems(o);
  o = pki_identity(g_fleet, "vehicle-1");
  o.permissions = dir + "/permissions.p7s";
  // And the participant refuses to start, naming the file.
  try {
    Participant p(84, "expired", {}, o);
    FAIL() << "a participant started with expired permissions";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(o.permissions), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aquafel::dds
