// The PKI files of a participant, checked with OpenSSL's libcrypto before Fast DDS loads them.
#include "aquafel/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cctype>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace aquafel::dds {
namespace fs = std::filesystem;

namespace {

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using P7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;

std::string openssl_error() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "unreadable";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

std::string asn1_time(const ASN1_TIME* t) {
  Bio b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

bool readable(const std::string& what, const std::string& path, std::vector<std::string>& p) {
  if (path.empty()) {
    p.push_back(what + ": no file given");
    return false;
  }
  std::ifstream f(path);
  if (!f) {
    p.push_back(what + " " + path + ": " + (fs::exists(path) ? "not readable" : "missing"));
    return false;
  }
  return true;
}

Cert load_cert(const std::string& what, const std::string& path, std::vector<std::string>& p) {
  if (!readable(what, path, p)) return nullptr;
  Bio b(BIO_new_file(path.c_str(), "r"));
  Cert c(b ? PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!c) {
    p.push_back(what + " " + path + ": not a PEM certificate (" + openssl_error() + ")");
    return nullptr;
  }
  if (X509_cmp_current_time(X509_get0_notBefore(c.get())) > 0)
    p.push_back(what + " " + path + ": not valid before " + asn1_time(X509_get0_notBefore(c.get())) +
                " (check the clock)");
  if (X509_cmp_current_time(X509_get0_notAfter(c.get())) < 0)
    p.push_back(what + " " + path + ": expired on " + asn1_time(X509_get0_notAfter(c.get())) +
                " (issue a new one: aquafel-pki issue)");
  return c;
}

std::string subject_of(X509* c) {
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(c), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string strip(std::string s) {  // "CN=a, O=b" == "CN=a,O=b"
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!(s[i] == ' ' && i > 0 && s[i - 1] == ',')) out += s[i];
  return out;
}

// The signed text of an S/MIME document, if `ca` signed it (the signer must be the CA itself).
bool signed_text(const std::string& what, const std::string& path, X509* ca, std::string& text,
                 std::vector<std::string>& p) {
  if (!readable(what, path, p)) return false;
  Bio in(BIO_new_file(path.c_str(), "r"));
  BIO* content = nullptr;
  P7 p7(in ? SMIME_read_PKCS7(in.get(), &content) : nullptr);
  Bio content_owner(content);
  if (!p7) {
    p.push_back(what + " " + path + ": not an S/MIME signed document (" + openssl_error() + ")");
    return false;
  }
  if (!ca) return false;
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  STACK_OF(X509)* signers = sk_X509_new_null();
  sk_X509_push(signers, ca);
  Bio out(BIO_new(BIO_s_mem()));
  const int ok = PKCS7_verify(p7.get(), signers, store.get(), content, out.get(),
                              PKCS7_TEXT | PKCS7_NOINTERN | PKCS7_NOVERIFY);
  sk_X509_free(signers);
  if (ok != 1) {
    ERR_clear_error();
    p.push_back(what + " " + path + ": not signed by the permissions CA (another fleet's PKI, or edited after signing)");
    return false;
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  text.assign(data, static_cast<std::size_t>(n));
  return true;
}

std::string element(const std::string& xml, const std::string& name) {
  const std::string open = "<" + name + ">", close = "</" + name + ">";
  const auto a = xml.find(open);
  if (a == std::string::npos) return "";
  const auto b = xml.find(close, a);
  if (b == std::string::npos) return "";
  std::string v = xml.substr(a + open.size(), b - a - open.size());
  while (!v.empty() && std::isspace(static_cast<unsigned char>(v.back()))) v.pop_back();
  while (!v.empty() && std::isspace(static_cast<unsigned char>(v.front()))) v.erase(v.begin());
  return v;
}

bool utc_time(const std::string& s, std::time_t& out) {
  std::tm tm{};
  if (!strptime(s.c_str(), "%Y-%m-%dT%H:%M:%S", &tm)) return false;
  out = timegm(&tm);
  return true;
}

}  // namespace

std::string identity_tag(const std::string& role, int id) {
  if (role == "server" || role == "monitor") return role;
  return role + "-" + std::to_string(id);
}

std::string identity_partition(const std::string& tag) {
  if (tag == "server") return "server";
  if (tag.rfind("node-", 0) == 0) return "zone." + tag.substr(5);
  if (tag.rfind("vehicle-", 0) == 0) return "vehicle." + tag.substr(8);
  return "";
}

SecurityOptions pki_identity(const std::string& dir, const std::string& tag) {
  const std::string d = fs::absolute(dir).lexically_normal().string();
  SecurityOptions o;
  o.enabled = true;
  o.identity_ca = d + "/ca/identity_ca.pem";
  o.permissions_ca = d + "/ca/permissions_ca.pem";
  o.governance = d + "/governance.p7s";
  o.certificate = d + "/identities/" + tag + "/cert.pem";
  o.private_key = d + "/identities/" + tag + "/key.pem";
  o.permissions = d + "/identities/" + tag + "/permissions.p7s";
  o.partition = identity_partition(tag);
  return o;
}

std::string certificate_subject(const std::string& pem_file) {
  std::vector<std::string> p;
  Cert c = load_cert("certificate", pem_file, p);
  if (!c) throw std::runtime_error(p.empty() ? "unreadable certificate " + pem_file : p.front());
  return subject_of(c.get());
}

std::vector<std::string> check_security(const SecurityOptions& o) {
  std::vector<std::string> p;
  if (!o.enabled) return p;
  Cert ca = load_cert("identity CA", o.identity_ca, p);
  Cert pca = load_cert("permissions CA", o.permissions_ca, p);
  Cert cert = load_cert("identity certificate", o.certificate, p);
  if (ca && X509_check_ca(ca.get()) < 1) p.push_back("identity CA " + o.identity_ca + ": not a CA certificate");
  if (pca && X509_check_ca(pca.get()) < 1) p.push_back("permissions CA " + o.permissions_ca + ": not a CA certificate");
  if (ca && pca && X509_cmp(ca.get(), pca.get()) == 0)
    p.push_back("identity CA " + o.identity_ca + " and permissions CA " + o.permissions_ca +
                " are the same certificate: with Fast DDS 2.9.1 (CVE-2023-24010) any participant could sign its own "
                "permissions; use two CAs (aquafel-pki init)");
  if (ca && cert && X509_verify(cert.get(), X509_get0_pubkey(ca.get())) != 1) {
    ERR_clear_error();
    p.push_back("identity certificate " + o.certificate + ": not signed by the identity CA " + o.identity_ca +
                " (another fleet's PKI?)");
  }
  if (readable("private key", o.private_key, p)) {
    Bio b(BIO_new_file(o.private_key.c_str(), "r"));
    Key k(b ? PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr) : nullptr);
    if (!k) {
      p.push_back("private key " + o.private_key + ": not a PEM private key (" + openssl_error() + ")");
    } else if (cert && X509_check_private_key(cert.get(), k.get()) != 1) {
      ERR_clear_error();
      p.push_back("private key " + o.private_key + ": does not belong to the certificate " + o.certificate);
    }
  }
  std::string gov, perm;
  if (signed_text("governance", o.governance, pca.get(), gov, p)) {
    if (element(gov, "allow_unauthenticated_participants") != "false")
      p.push_back("governance " + o.governance + ": allow_unauthenticated_participants must be false");
  }
  if (signed_text("permissions", o.permissions, pca.get(), perm, p) && cert) {
    const std::string subject = subject_of(cert.get());
    const std::string granted = element(perm, "subject_name");
    if (strip(granted) != strip(subject))
      p.push_back("permissions " + o.permissions + ": granted to '" + granted + "', but the certificate " +
                  o.certificate + " is '" + subject + "' (RFC 2253 order)");
    std::time_t from = 0, to = 0;
    const std::time_t now = std::time(nullptr);
    const std::string nb = element(perm, "not_before"), na = element(perm, "not_after");
    if (!utc_time(nb, from) || !utc_time(na, to)) {
      p.push_back("permissions " + o.permissions + ": no valid <validity> dates");
    } else {
      if (now < from) p.push_back("permissions " + o.permissions + ": not valid before " + nb + " UTC (check the clock)");
      if (now > to) p.push_back("permissions " + o.permissions + ": expired on " + na + " UTC (aquafel-pki issue)");
    }
  }
  return p;
}

}  // namespace aquafel::dds
