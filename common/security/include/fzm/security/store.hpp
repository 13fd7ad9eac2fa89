#pragma once
/// @file
/// A security directory, as `fzm security init DIR` writes it:
///
///   DIR/ca.pem                         the CA's certificate: identity CA and permissions CA (one CA)
///   DIR/private/ca.key                 the CA's private key: stays on the machine that signs (mode 0600)
///   DIR/governance.xml, governance.p7s the domain governance, and the same signed (S/MIME) by the CA
///   DIR/identities/NAME/role           the identity's role (roles.hpp)
///   DIR/identities/NAME/cert.pem       its certificate (subject CN=NAME), signed by the CA
///   DIR/identities/NAME/key.pem        its private key (mode 0600)
///   DIR/identities/NAME/permissions.xml, permissions.p7s  its permissions, and the same signed by the CA
///
/// A process under deploy/profiles/secure.xml needs $FZM_SECURITY_DIR (a
/// copy of DIR without private/ and with only its own identities/) and
/// $FZM_IDENTITY=NAME. Every cryptographic step is the openssl tool's.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "fzm/security/documents.hpp"

namespace fzm::security {

namespace fs = std::filesystem;

struct Paths {
  fs::path dir;
  fs::path ca_cert() const { return dir / "ca.pem"; }
  fs::path ca_key() const { return dir / "private" / "ca.key"; }
  fs::path governance_xml() const { return dir / "governance.xml"; }
  fs::path governance_p7s() const { return dir / "governance.p7s"; }
  fs::path identity(const std::string& name) const { return dir / "identities" / name; }
  fs::path cert(const std::string& name) const { return identity(name) / "cert.pem"; }
  fs::path key(const std::string& name) const { return identity(name) / "key.pem"; }
  fs::path role(const std::string& name) const { return identity(name) / "role"; }
  fs::path permissions_xml(const std::string& name) const { return identity(name) / "permissions.xml"; }
  fs::path permissions_p7s(const std::string& name) const { return identity(name) / "permissions.p7s"; }
};

// The building blocks, also for tests that need a CA of their own, an
// expired certificate or a forged document.
struct CaFiles {
  fs::path cert;
  fs::path key;
};
// A self-signed CA (ECDSA P-256, SHA-256) valid for `days` from an hour ago.
void make_ca(const CaFiles& ca, const std::string& common_name, int days);
// A key and a certificate with subject CN=`name`, signed by `ca`, valid over [from, to].
void make_identity(const CaFiles& ca, const std::string& name, const fs::path& cert, const fs::path& key,
                   TimePoint from, TimePoint to);
// `text` written to `xml` and S/MIME-signed by `ca` into `p7s`.
void sign_document(const CaFiles& ca, const std::string& text, const fs::path& xml, const fs::path& p7s);
// The content of `p7s` if its signature verifies against `ca_cert`; throws
// SecurityError with openssl's reason otherwise.
std::string verified_content(const fs::path& ca_cert, const fs::path& p7s);

// A name fit for an identity (and a directory): [A-Za-z0-9._-]+.
bool valid_identity_name(const std::string& name);

// `fzm security init DIR`: the CA, the governance and one identity per role
// (Role::identity). Refuses a DIR that already has a CA. 0 on success.
int init(const fs::path& dir, int days, std::ostream& out, std::ostream& err);
// `fzm security add DIR NAME --role ROLE`: one more identity, signed by DIR's CA.
int add(const fs::path& dir, const std::string& name, const std::string& role, int days, std::ostream& out,
        std::ostream& err);
// `fzm security check DIR`: every problem, one a line, "FILE: what is wrong"; 0 when none.
int check(const fs::path& dir, std::ostream& out, std::ostream& err);
// The problems `check` prints.
std::vector<std::string> problems(const fs::path& dir);

}  // namespace fzm::security
