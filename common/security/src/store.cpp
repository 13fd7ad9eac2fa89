#include "fzm/security/store.hpp"

#include <stdlib.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <ostream>
#include <sstream>

#include "fzm/security/openssl.hpp"
#include "text.hpp"

namespace fzm::security {
namespace {

using detail::trimmed;

using namespace std::chrono_literals;

// A temporary directory, removed when done.
class TempDir {
 public:
  TempDir() {
    char name[] = "/tmp/fzm-security-XXXXXX";
    if (::mkdtemp(name) == nullptr) throw SecurityError("cannot create a temporary directory");
    path_ = name;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw SecurityError("cannot read " + p.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw SecurityError("cannot write " + p.string());
}

// openssl's own date format for `openssl ca -startdate/-enddate`.
std::string openssl_time(TimePoint t) {
  const std::time_t c = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&c, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d%H%M%SZ", &tm);
  return buf;
}

// openssl verify's reason ("certificate has expired"), or its whole output.
std::string verify_reason(const std::string& output) {
  std::istringstream in(output);
  std::string line;
  std::string reasons;
  while (std::getline(in, line)) {
    const auto at = line.find("lookup: ");
    if (line.rfind("error ", 0) == 0 && at != std::string::npos)
      reasons += (reasons.empty() ? "" : "; ") + line.substr(at + 8);
  }
  return reasons.empty() ? trimmed(output) : reasons;
}

// The certificate chains to `ca` and is within its dates now.
std::string certificate_problem(const fs::path& ca, const fs::path& cert) {
  const auto r = run_openssl({"verify", "-CAfile", ca.string(), cert.string()});
  if (r.exit_code == 0 && r.output.find(": OK") != std::string::npos) return {};
  return verify_reason(r.output);
}

void add_identity(const Paths& paths, const CaFiles& ca, const std::string& name, const Role& role,
                  int days) {
  const auto now = std::chrono::system_clock::now();
  // An hour back: hosts whose clocks differ a little accept it at once.
  const auto from = now - 1h;
  const auto to = now + std::chrono::hours(24) * days;
  fs::create_directories(paths.identity(name));
  make_identity(ca, name, paths.cert(name), paths.key(name), from, to);
  write_file(paths.role(name), std::string(role.name) + "\n");
  sign_document(ca, permissions_xml(name, role, from, to), paths.permissions_xml(name),
                paths.permissions_p7s(name));
}

}  // namespace

void make_ca(const CaFiles& ca, const std::string& common_name, int days) {
  openssl({"req",
           "-x509",
           "-new",
           "-newkey",
           "ec",
           "-pkeyopt",
           "ec_paramgen_curve:prime256v1",
           "-nodes",
           "-sha256",
           "-keyout",
           ca.key.string(),
           "-out",
           ca.cert.string(),
           "-days",
           std::to_string(days),
           "-subj",
           "/CN=" + common_name,
           "-addext",
           "basicConstraints=critical,CA:TRUE",
           "-addext",
           "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"},
          "creating the CA " + ca.cert.string());
  fs::permissions(ca.key, fs::perms::owner_read | fs::perms::owner_write);
}

void make_identity(const CaFiles& ca, const std::string& name, const fs::path& cert, const fs::path& key,
                   TimePoint from, TimePoint to) {
  TempDir tmp;
  const fs::path csr = tmp.path() / "request.csr";
  openssl({"req", "-new", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-keyout",
           key.string(), "-out", csr.string(), "-subj", "/CN=" + name},
          "creating the key of " + name);
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
  // `openssl ca` rather than `openssl x509 -req`: it takes both dates.
  write_file(tmp.path() / "ca.cnf",
             "[ ca ]\ndefault_ca = fzm\n"
             "[ fzm ]\ndatabase = index.txt\nserial = serial\nnew_certs_dir = .\ndefault_md = sha256\n"
             "policy = any\nunique_subject = no\ncopy_extensions = none\nx509_extensions = leaf\n"
             "[ any ]\ncommonName = supplied\n"
             "[ leaf ]\nbasicConstraints = critical,CA:FALSE\nkeyUsage = critical,digitalSignature\n");
  write_file(tmp.path() / "index.txt", "");
  openssl(
      {"ca", "-batch", "-create_serial", "-config", "ca.cnf", "-cert", fs::absolute(ca.cert).string(),
       "-keyfile", fs::absolute(ca.key).string(), "-in", csr.string(), "-out", fs::absolute(cert).string(),
       "-notext", "-startdate", openssl_time(from), "-enddate", openssl_time(to)},
      "signing the certificate of " + name, tmp.path());
}

void sign_document(const CaFiles& ca, const std::string& text, const fs::path& xml, const fs::path& p7s) {
  write_file(xml, text);
  openssl({"smime", "-sign", "-text", "-in", xml.string(), "-out", p7s.string(), "-signer", ca.cert.string(),
           "-inkey", ca.key.string()},
          "signing " + xml.string());
}

namespace {
// S/MIME's canonical text has CRLF line ends: compare without them.
std::string without_cr(std::string s) {
  s.erase(std::remove(s.begin(), s.end(), '\r'), s.end());
  return s;
}
}  // namespace

std::string verified_content(const fs::path& ca_cert, const fs::path& p7s) {
  TempDir tmp;
  const fs::path out = tmp.path() / "content";
  const auto r = run_openssl(
      {"smime", "-verify", "-text", "-in", p7s.string(), "-CAfile", ca_cert.string(), "-out", out.string()});
  if (r.exit_code != 0)
    throw SecurityError("signature does not verify against " + ca_cert.string() + ": " + trimmed(r.output));
  return without_cr(read_file(out));
}

bool valid_identity_name(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
}

int init(const fs::path& dir, int days, std::ostream& out, std::ostream& err) {
  const Paths paths{dir};
  if (days < 1) {
    err << "fzm security init: --days must be at least 1\n";
    return 2;
  }
  if (fs::exists(paths.ca_cert()) || fs::exists(paths.ca_key())) {
    err << "fzm security init: " << dir.string()
        << " already has a CA; add identities with `fzm security add`, or choose another directory\n";
    return 1;
  }
  try {
    fs::create_directories(paths.ca_key().parent_path());
    fs::permissions(paths.ca_key().parent_path(), fs::perms::owner_all);
    const CaFiles ca{paths.ca_cert(), paths.ca_key()};
    make_ca(ca, "fzm-ca", days);
    sign_document(ca, governance_xml(), paths.governance_xml(), paths.governance_p7s());
    for (const auto& role : roles()) add_identity(paths, ca, std::string(role.identity), role, days);
  } catch (const std::exception& e) {
    err << "fzm security init: " << e.what() << "\n";
    return 1;
  }
  out << "CA:         " << paths.ca_cert().string()
      << " (identity and permissions CA; its key: " << paths.ca_key().string() << ", keep it off the hosts)\n"
      << "governance: " << paths.governance_p7s().string() << "\n";
  for (const auto& role : roles())
    out << "identity:   " << paths.identity(std::string(role.identity)).string() << " (role " << role.name
        << ")\n";
  out << "valid for " << days << " day(s); run `fzm security check " << dir.string() << "`\n";
  return 0;
}

int add(const fs::path& dir, const std::string& name, const std::string& role_name, int days,
        std::ostream& out, std::ostream& err) {
  const Paths paths{dir};
  const Role* role = find_role(role_name);
  if (role == nullptr) {
    err << "fzm security add: no role '" << role_name << "'; the roles are:";
    for (const auto& r : roles()) err << " " << r.name;
    err << "\n";
    return 2;
  }
  if (!valid_identity_name(name)) {
    err << "fzm security add: '" << name << "' is not a valid identity name ([A-Za-z0-9._-]+)\n";
    return 2;
  }
  if (days < 1) {
    err << "fzm security add: --days must be at least 1\n";
    return 2;
  }
  if (!fs::exists(paths.ca_cert()) || !fs::exists(paths.ca_key())) {
    err << "fzm security add: " << dir.string() << " has no CA (" << paths.ca_cert().string() << ", "
        << paths.ca_key().string() << "); run `fzm security init` first\n";
    return 1;
  }
  if (fs::exists(paths.identity(name))) {
    err << "fzm security add: identity " << name << " exists (" << paths.identity(name).string() << ")\n";
    return 1;
  }
  try {
    add_identity(paths, CaFiles{paths.ca_cert(), paths.ca_key()}, name, *role, days);
  } catch (const std::exception& e) {
    err << "fzm security add: " << e.what() << "\n";
    return 1;
  }
  out << "identity: " << paths.identity(name).string() << " (role " << role->name << ", " << days
      << " day(s)); run it with FZM_IDENTITY=" << name << "\n";
  return 0;
}

std::vector<std::string> problems(const fs::path& dir) {
  const Paths paths{dir};
  std::vector<std::string> p;
  auto note = [&p](const fs::path& file, const std::string& what) {
    p.push_back(file.string() + ": " + what);
  };
  if (!fs::exists(paths.ca_cert())) {
    note(paths.ca_cert(), "missing (not a security directory? `fzm security init` makes one)");
    return p;
  }
  if (auto why = certificate_problem(paths.ca_cert(), paths.ca_cert()); !why.empty())
    note(paths.ca_cert(), why);

  // The governance.
  if (!fs::exists(paths.governance_p7s())) {
    note(paths.governance_p7s(), "missing");
  } else {
    try {
      const std::string content = verified_content(paths.ca_cert(), paths.governance_p7s());
      for (const auto& what : governance_problems(content)) note(paths.governance_p7s(), what);
      if (fs::exists(paths.governance_xml()) && without_cr(read_file(paths.governance_xml())) != content)
        note(paths.governance_xml(), "differs from the signed governance.p7s (edited without signing?)");
    } catch (const SecurityError& e) {
      note(paths.governance_p7s(), e.what());
    }
  }

  // Every identity.
  const fs::path ids = dir / "identities";
  std::vector<std::string> names;
  if (fs::is_directory(ids))
    for (const auto& e : fs::directory_iterator(ids))
      if (e.is_directory()) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  if (names.empty()) note(ids, "no identity");
  const auto now = std::chrono::system_clock::now();
  for (const auto& name : names) {
    const Role* role = nullptr;
    if (!fs::exists(paths.role(name))) {
      note(paths.role(name), "missing: which role is this identity?");
    } else {
      const std::string r = trimmed(read_file(paths.role(name)));
      role = find_role(r);
      if (role == nullptr) note(paths.role(name), "no role '" + r + "'");
    }
    if (!fs::exists(paths.cert(name))) {
      note(paths.cert(name), "missing");
    } else {
      if (auto why = certificate_problem(paths.ca_cert(), paths.cert(name)); !why.empty())
        note(paths.cert(name), why);
      const auto subject = run_openssl(
          {"x509", "-in", paths.cert(name).string(), "-noout", "-subject", "-nameopt", "RFC2253"});
      const std::string want = "subject=" + subject_of(name);
      if (subject.exit_code != 0 || trimmed(subject.output) != want)
        note(paths.cert(name), "subject is '" + trimmed(subject.output) + "', must be " + subject_of(name));
      if (!fs::exists(paths.key(name))) {
        note(paths.key(name), "missing");
      } else {
        const auto cert_key = run_openssl({"x509", "-in", paths.cert(name).string(), "-noout", "-pubkey"});
        const auto own_key = run_openssl({"pkey", "-in", paths.key(name).string(), "-pubout"});
        if (own_key.exit_code != 0 || cert_key.exit_code != 0 || cert_key.output != own_key.output)
          note(paths.key(name), "is not the key of " + paths.cert(name).string());
      }
    }
    if (!fs::exists(paths.permissions_p7s(name))) {
      note(paths.permissions_p7s(name), "missing");
      continue;
    }
    try {
      const std::string content = verified_content(paths.ca_cert(), paths.permissions_p7s(name));
      if (role != nullptr)
        for (const auto& what : permissions_problems(content, name, *role, now))
          note(paths.permissions_p7s(name), what);
      if (fs::exists(paths.permissions_xml(name)) &&
          without_cr(read_file(paths.permissions_xml(name))) != content)
        note(paths.permissions_xml(name),
             "differs from the signed permissions.p7s (edited without signing?)");
    } catch (const SecurityError& e) {
      note(paths.permissions_p7s(name), e.what());
    }
  }
  return p;
}

int check(const fs::path& dir, std::ostream& out, std::ostream& err) {
  std::vector<std::string> found;
  try {
    found = problems(dir);
  } catch (const std::exception& e) {
    err << "fzm security check: " << e.what() << "\n";
    return 1;
  }
  for (const auto& line : found) err << line << "\n";
  if (!found.empty()) {
    err << "fzm security check: " << found.size() << " problem(s) in " << dir.string() << "\n";
    return 1;
  }
  std::size_t n = 0;
  if (fs::is_directory(dir / "identities"))
    for (const auto& e : fs::directory_iterator(dir / "identities")) n += e.is_directory() ? 1 : 0;
  out << dir.string() << ": ok (CA, governance, " << n
      << " identities: certificates chain to the CA and are in date, signatures verify, permissions match "
         "the "
         "catalogue's roles)\n";
  return 0;
}

}  // namespace fzm::security
