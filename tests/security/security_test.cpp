// The secured system and its intruders (issue 17, item 6): every process on
// 127.0.0.1, on a leased domain, under deploy/profiles/secure.xml with the
// identities `fzm security init` makes. Each test ends by itself: the
// simulator runs a bounded number of steps, each probe a bounded time.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <thread>

#include "fzm/process/child.hpp"
#include "fzm/security/documents.hpp"
#include "fzm/security/openssl.hpp"
#include "fzm/security/store.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::security {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::command_for;

const std::string kSecure = std::string(FZM_SOURCE_DIR) + "/deploy/profiles/secure.xml";
constexpr int kStepLimit = 3;  // fzm-sim's exit status at its step limit (docs/sim.md)
const std::string kRobuter = std::string(FZM_SOURCE_DIR) + "/scenarios/robuter/local_a.yaml";

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string hex_of(const std::string& bytes) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (const unsigned char c : bytes) {
    out += kHex[c >> 4];
    out += kHex[c & 15];
  }
  return out;
}

class SecureSystem : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/fzm-security-it-XXXXXX";
    ASSERT_NE(::mkdtemp(name), nullptr);
    root_ = name;
    // What `fzm security init` makes, for the identities these tests run
    // (init makes all nine: seconds of openssl on a loaded machine).
    const Paths paths{dir()};
    fs::create_directories(paths.ca_key().parent_path());
    make_ca(real_ca(), "fzm-ca", 2);
    sign_document(real_ca(), governance_xml(), paths.governance_xml(), paths.governance_p7s());
    std::ostringstream out;
    std::ostringstream err;
    for (const auto& [id, role] :
         {std::pair{"fzm-sim", "sim"}, {"fzm-navigator", "navigator"}, {"fzm-tools", "tool"}})
      ASSERT_EQ(add(dir(), id, role, 2, out, err), 0) << err.str();
  }
  void TearDown() override {
    children_.clear();  // terminated and reaped
    if (!HasFailure())
      fs::remove_all(root_);
    else
      std::fprintf(stderr, "kept %s for inspection\n", root_.c_str());
  }
  fs::path dir() const { return root_ / "sec"; }

  // Starts `argv` with FZM_DOMAIN and `env`, its output in root_/<name>.log.
  process::Child& start(const std::string& name, std::vector<std::string> argv,
                        std::map<std::string, std::string> env = {}) {
    env.emplace("FZM_DOMAIN", std::to_string(domain_.id()));
    process::Spec spec;
    spec.argv = std::move(argv);
    spec.env = std::move(env);
    spec.output = process::Output::kFile;
    spec.output_file = log(name).string();
    children_.push_back(std::make_unique<process::Child>(process::Child::spawn(spec)));
    return *children_.back();
  }
  fs::path log(const std::string& name) const { return root_ / (name + ".log"); }
  std::map<std::string, std::string> as(const std::string& identity,
                                        const fs::path& security_dir = {}) const {
    return {{"FZM_SECURITY_DIR", (security_dir.empty() ? dir() : security_dir).string()},
            {"FZM_IDENTITY", identity}};
  }
  // fzm-sim secured, real time, `steps` steps of 50 ms, then it ends
  // (exit status 3, kStepLimit: the scenario's goal is not the point here).
  process::Child& start_sim(int steps) {
    return start("sim",
                 command_for("fzm-sim", {"--scenario", kRobuter, "--mode", "realtime", "--step-limit",
                                         std::to_string(steps), "--profile", kSecure, "--summary",
                                         (root_ / "summary.json").string()}),
                 as("fzm-sim"));
  }
  static int wait_end(process::Child& c, std::chrono::milliseconds timeout = 20s) {
    const auto s = c.wait_for(timeout);
    return s ? s->shell_code() : -1;
  }
  // fzm-sim's own count of the drive and joint commands it received.
  long commands_received() const {
    const std::string text = slurp(log("sim"));
    const auto at = text.rfind("commands received: ");
    if (at == std::string::npos) return -1;
    return std::strtol(text.c_str() + at + 19, nullptr, 10);
  }

  // An identity of `ca` whose participant key (DDS Security: from the
  // SHA-256 of the subject's DER) is below fzm-sim's, so it opens the
  // handshake and fzm-sim is the side that examines its certificate.
  std::string initiator_name(const std::string& prefix) {
    auto key_of = [this](const std::string& cn) {
      // SEQUENCE { SET { SEQUENCE { OID 2.5.4.3, UTF8String cn } } }, as openssl req -subj writes it
      const std::string atv = std::string("\x06\x03\x55\x04\x03\x0c", 6) + static_cast<char>(cn.size()) + cn;
      const std::string rdn = std::string("\x30") + static_cast<char>(atv.size()) + atv;
      const std::string set = std::string("\x31") + static_cast<char>(rdn.size()) + rdn;
      const std::string name = std::string("\x30") + static_cast<char>(set.size()) + set;
      const fs::path der = root_ / "subject.der";
      std::ofstream(der, std::ios::binary) << name;
      const fs::path md = root_ / "subject.sha256";
      openssl({"dgst", "-sha256", "-binary", "-out", md.string(), der.string()}, "hashing a subject");
      return hex_of(slurp(md)).substr(0, 12);
    };
    const std::string sim = key_of("fzm-sim");
    for (int i = 0; i < 64; ++i) {
      const std::string cn = prefix + std::to_string(i);
      if (key_of(cn) < sim) return cn;
    }
    ADD_FAILURE() << "no name below fzm-sim's key";
    return prefix;
  }

  // A forger's directory: identity CA `cert_ca` (ca.pem) and permissions CA
  // `forger_ca` (permissions-ca.pem, and forger_profile() reads it), the
  // governance signed by `forger_ca`, and one identity `name` whose
  // certificate is `cert_ca`'s and whose permissions (role `role`) are
  // `forger_ca`'s.
  fs::path forged_dir(const std::string& dirname, const std::string& name, const CaFiles& cert_ca,
                      const CaFiles& forger_ca, const std::string& role, TimePoint from, TimePoint to) {
    const Paths p{root_ / dirname};
    fs::create_directories(p.identity(name));
    fs::copy_file(cert_ca.cert, p.ca_cert());
    fs::copy_file(forger_ca.cert, p.dir / "permissions-ca.pem");
    sign_document(forger_ca, governance_xml(), p.governance_xml(), p.governance_p7s());
    make_identity(cert_ca, name, p.cert(name), p.key(name), from, to);
    const auto now = std::chrono::system_clock::now();
    sign_document(forger_ca, permissions_xml(name, *find_role(role), now - 1h, now + 24h),
                  p.permissions_xml(name), p.permissions_p7s(name));
    return p.dir;
  }
  // secure.xml with the permissions CA taken from permissions-ca.pem: what
  // a forger runs with.
  std::string forger_profile() {
    const fs::path file = root_ / "forger.xml";
    if (fs::exists(file)) return file.string();
    std::string xml = slurp(kSecure);
    const std::string from = "permissions_ca</name>\n              <value>file://${FZM_SECURITY_DIR}/ca.pem";
    const auto at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << "secure.xml changed: update forger_profile()";
    if (at != std::string::npos)
      xml.replace(
          at, from.size(),
          "permissions_ca</name>\n              <value>file://${FZM_SECURITY_DIR}/permissions-ca.pem");
    std::ofstream(file) << xml;
    return file.string();
  }
  CaFiles real_ca() const { return {Paths{dir()}.ca_cert(), Paths{dir()}.ca_key()}; }
  CaFiles other_ca() {
    CaFiles ca{root_ / "other-ca.pem", root_ / "other-ca.key"};
    if (!fs::exists(ca.cert)) make_ca(ca, "fzm-ca", 2);  // the same name: only the key differs
    return ca;
  }

  fs::path root_;
  testing::DomainLease domain_;
  std::vector<std::unique_ptr<process::Child>> children_;
};

// The positive case: the Robuter scenario in lockstep, fzm-sim and
// fzm-navigator each with its own identity, reaches its goal with the same
// state hash as the unsecured run (scenarios/robuter/local_a.expected.json).
TEST_F(SecureSystem, LockstepRunReachesTheGoalWithTheUnsecuredHash) {
  auto& nav = start("navigator", command_for("fzm-navigator", {"--profile", kSecure}), as("fzm-navigator"));
  auto& sim = start("sim",
                    command_for("fzm-sim", {"--scenario", kRobuter, "--profile", kSecure, "--summary",
                                            (root_ / "summary.json").string()}),
                    as("fzm-sim"));
  ASSERT_EQ(wait_end(sim, 40s), 0) << slurp(log("sim")) << slurp(log("navigator"));
  nav.terminate();
  const std::string summary = slurp(root_ / "summary.json");
  EXPECT_NE(summary.find("\"goals_met\""), std::string::npos) << summary;
  const std::string expected = slurp(fs::path(FZM_SOURCE_DIR) / "scenarios/robuter/local_a.expected.json");
  const auto at = expected.find("\"state_hash\": \"");
  ASSERT_NE(at, std::string::npos) << expected;
  const std::string hash = expected.substr(at + 15, 16);
  EXPECT_NE(summary.find("\"state_hash\":\"" + hash + "\""), std::string::npos) << summary;
}

// A secured peer that stalls for 8 s -- longer than the 4 s lease the
// profile had -- and runs on is still heard afterwards. Fast DDS drops a
// peer whose lease ran out and, secured, never authenticates it again while
// it runs (docs/deploy.md, "Leases under DDS Security"): with the old lease
// the listener received nothing after its pause (as fzm-sim once heard no
// navigator in CI's run of multihost.exp3_secure). The drop, were it to
// happen, is named in fzm-sim's log.
TEST_F(SecureSystem, APeerThatStallsLongerThanTheOldLeaseIsStillHeardAfterwards) {
  auto& listener = start("listener",
                         command_for("fzm-security-probe",
                                     {"listen", "--ms", "16000", "--late-ms", "3000", "--profile", kSecure}),
                         as("fzm-tools"));
  auto& sim = start_sim(400);  // 20 s of real time
  std::this_thread::sleep_for(4s);
  listener.signal_group(SIGSTOP);
  std::this_thread::sleep_for(8s);
  listener.signal_group(SIGCONT);
  EXPECT_EQ(wait_end(listener, 30s), 0);
  EXPECT_EQ(wait_end(sim, 30s), kStepLimit) << slurp(log("sim"));
  const std::string l = slurp(log("listener"));
  EXPECT_NE(l.find("matched=1"), std::string::npos) << l;
  EXPECT_EQ(l.find("late=0\n"), std::string::npos) << l << slurp(log("sim"));
  EXPECT_EQ(slurp(log("sim")).find("lost participant"), std::string::npos) << slurp(log("sim"));
}

// (a) Without an identity of the CA -- no security at all, or a CA of its
// own -- a participant discovers none of fzm-sim's endpoints and receives
// nothing of fzm/mobile/state; one with the CA's tool identity, beside
// them, receives the state (so the test can fail).
TEST_F(SecureSystem, ParticipantsWithoutAnIdentityOfTheCaSeeNothing) {
  const auto now = std::chrono::system_clock::now();
  const auto self_made =
      forged_dir("self-made", "fzm-tools", other_ca(), other_ca(), "tool", now - 1h, now + 24h);
  auto& plain = start("plain", command_for("fzm-security-probe", {"listen", "--ms", "4500"}));
  auto& own_ca = start(
      "own-ca", command_for("fzm-security-probe", {"listen", "--ms", "4500", "--profile", forger_profile()}),
      as("fzm-tools", self_made));
  auto& control =
      start("control", command_for("fzm-security-probe", {"listen", "--ms", "4500", "--profile", kSecure}),
            as("fzm-tools"));
  auto& sim = start_sim(90);
  EXPECT_EQ(wait_end(plain), 0);
  EXPECT_EQ(wait_end(own_ca), 0);
  EXPECT_EQ(wait_end(control), 0);
  EXPECT_EQ(wait_end(sim), kStepLimit) << slurp(log("sim"));
  const std::string p = slurp(log("plain"));
  const std::string o = slurp(log("own-ca"));
  const std::string c = slurp(log("control"));
  EXPECT_NE(p.find("samples=0 matched=0"), std::string::npos) << p;
  EXPECT_NE(p.find("endpoints=0"), std::string::npos) << p;
  EXPECT_NE(o.find("samples=0 matched=0"), std::string::npos) << o;
  EXPECT_NE(o.find("endpoints=0"), std::string::npos) << o;
  EXPECT_EQ(c.find("samples=0"), std::string::npos) << c;
  EXPECT_NE(c.find("matched=1"), std::string::npos) << c;
}

// (b) A valid identity without the permission to write drive commands
// cannot even create the writer; one that forges its permissions (signed by
// a CA of its own) creates it but fzm-sim refuses the participant: fzm-sim
// counts 0 commands. Then the navigator's identity, as a control, is heard.
TEST_F(SecureSystem, NoDriveCommandReachesTheSimulatorWithoutThePermission) {
  std::ostringstream out;
  std::ostringstream err;
  ASSERT_EQ(add(dir(), "intruder", "tool", 1, out, err), 0) << err.str();
  const auto now = std::chrono::system_clock::now();
  const auto forged =
      forged_dir("forged", "intruder", real_ca(), other_ca(), "navigator", now - 1h, now + 24h);
  auto& denied =
      start("denied", command_for("fzm-security-probe", {"drive", "--ms", "3000", "--profile", kSecure}),
            as("intruder"));
  auto& forger = start(
      "forger", command_for("fzm-security-probe", {"drive", "--ms", "3500", "--profile", forger_profile()}),
      as("intruder", forged));
  auto& sim = start_sim(70);
  EXPECT_EQ(wait_end(denied), 3) << slurp(log("denied"));
  EXPECT_EQ(wait_end(forger), 0) << slurp(log("forger"));
  ASSERT_EQ(wait_end(sim), kStepLimit) << slurp(log("sim"));
  EXPECT_NE(slurp(log("denied")).find("writer refused"), std::string::npos) << slurp(log("denied"));
  EXPECT_NE(slurp(log("forger")).find("writer created matched=0"), std::string::npos) << slurp(log("forger"));
  EXPECT_EQ(commands_received(), 0) << slurp(log("sim"));

  // The control: the navigator's identity, same probe, same simulator.
  children_.clear();
  auto& nav =
      start("control", command_for("fzm-security-probe", {"drive", "--ms", "3000", "--profile", kSecure}),
            as("fzm-navigator"));
  auto& sim2 = start_sim(60);
  EXPECT_EQ(wait_end(nav), 0);
  ASSERT_EQ(wait_end(sim2), kStepLimit) << slurp(log("sim"));
  EXPECT_NE(slurp(log("control")).find("matched=1"), std::string::npos) << slurp(log("control"));
  EXPECT_GT(commands_received(), 0) << slurp(log("sim"));
}

// (c) A certificate that expired while its process ran, and one signed by
// another CA, are refused, and fzm-sim (the side that examined them) logs
// why. Each intruder's name puts it first in the handshake (initiator_name).
TEST_F(SecureSystem, ExpiredAndForeignCertificatesAreRefusedAndLogged) {
  const std::string late = initiator_name("late");
  const std::string alien = initiator_name("alien");
  const Paths paths{dir()};
  std::ostringstream out;
  std::ostringstream err;
  ASSERT_EQ(add(dir(), late, "tool", 1, out, err), 0) << err.str();
  const auto now = std::chrono::system_clock::now();
  const auto foreign = forged_dir("foreign", alien, other_ca(), other_ca(), "tool", now - 1h, now + 24h);
  // Valid for 5 more seconds: its own participant starts, then it expires.
  const auto t = std::chrono::system_clock::now();
  make_identity(real_ca(), late, paths.cert(late), paths.key(late), t - 1h, t + 5s);
  auto& expired =
      start("expired", command_for("fzm-security-probe", {"listen", "--ms", "10000", "--profile", kSecure}),
            as(late));
  auto& stranger =
      start("stranger",
            command_for("fzm-security-probe", {"listen", "--ms", "10000", "--profile", forger_profile()}),
            as(alien, foreign));
  ASSERT_TRUE(testing::wait_until(
      [&] { return slurp(log("expired")).find("probe: participant created") != std::string::npos; },
      std::chrono::duration_cast<std::chrono::milliseconds>(t + 4500ms - std::chrono::system_clock::now())))
      << "the probe did not start before its certificate expired: " << slurp(log("expired"));
  std::this_thread::sleep_until(t + 6s);
  auto& sim = start_sim(60);
  EXPECT_EQ(wait_end(sim), kStepLimit) << slurp(log("sim"));
  EXPECT_EQ(wait_end(expired), 0) << slurp(log("expired"));
  EXPECT_EQ(wait_end(stranger), 0) << slurp(log("stranger"));
  const std::string s = slurp(log("sim"));
  EXPECT_NE(s.find("certificate has expired"), std::string::npos) << s;
  EXPECT_NE(s.find("unable to get local issuer certificate"), std::string::npos) << s;
  EXPECT_NE(slurp(log("expired")).find("samples=0 matched=0"), std::string::npos) << slurp(log("expired"));
  EXPECT_NE(slurp(log("stranger")).find("samples=0 matched=0"), std::string::npos) << slurp(log("stranger"));
}

// A secured process whose files are missing stops at once, naming the file;
// one without $FZM_IDENTITY names the variable.
TEST_F(SecureSystem, MissingFilesAreNamed) {
  const Paths paths{dir()};
  fs::remove(paths.permissions_p7s("fzm-navigator"));
  auto& nav = start("navigator", command_for("fzm-navigator", {"--profile", kSecure}), as("fzm-navigator"));
  EXPECT_NE(wait_end(nav, 10s), 0);
  EXPECT_NE(
      slurp(log("navigator")).find(paths.permissions_p7s("fzm-navigator").string() + "', which is missing"),
      std::string::npos)
      << slurp(log("navigator"));
  auto& anon = start("anon", command_for("fzm-navigator", {"--profile", kSecure}),
                     {{"FZM_SECURITY_DIR", dir().string()}});
  EXPECT_NE(wait_end(anon, 10s), 0);
  EXPECT_NE(slurp(log("anon")).find("FZM_IDENTITY"), std::string::npos) << slurp(log("anon"));
}

}  // namespace
}  // namespace fzm::security
