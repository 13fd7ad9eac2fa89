// The roles' allow-lists against the catalogue, the documents, and
// `fzm security init|add|check` on a real directory (openssl, no DDS).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "fzm/contract/catalogue.hpp"
#include "fzm/security/documents.hpp"
#include "fzm/security/openssl.hpp"
#include "fzm/security/roles.hpp"
#include "fzm/security/store.hpp"

namespace fzm::security {
namespace {

namespace fs = std::filesystem;

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// The roles that may publish (or subscribe to) `topic`, by the allow-list.
std::vector<std::string> allowed(const std::string& topic, bool publish) {
  std::vector<std::string> out;
  for (const auto& r : roles()) {
    const auto topics = publish ? allowed_publish(r) : allowed_subscribe(r);
    if (std::find(topics.begin(), topics.end(), topic) != topics.end()) out.emplace_back(r.name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// What the catalogue's text names plus the documented deviations
// (subscribe-all roles count as named for every subscription).
std::vector<std::string> expected(const contract::TopicSpec& spec, bool publish) {
  auto named = roles_named_by(publish ? spec.publishers : spec.subscribers);
  std::set<std::string> out(named.begin(), named.end());
  for (const auto& d : deviations())
    if (d.topic == spec.name && d.publish == publish) out.emplace(d.role);
  if (!publish)
    for (const auto& r : roles())
      if (r.subscribes_all) out.emplace(r.name);
  return {out.begin(), out.end()};
}

TEST(SecurityRoles, AllowListAgreesWithTheCatalogueForEveryTopic) {
  for (const auto& spec : contract::all_topic_specs()) {
    EXPECT_EQ(join(allowed(std::string(spec.name), true)), join(expected(spec, true)))
        << "publishers of " << spec.name << " (catalogue: \"" << spec.publishers << "\")";
    EXPECT_EQ(join(allowed(std::string(spec.name), false)), join(expected(spec, false)))
        << "subscribers of " << spec.name << " (catalogue: \"" << spec.subscribers << "\")";
  }
}

TEST(SecurityRoles, EveryDeviationIsNeededAndEveryTopicIsInTheCatalogue) {
  const auto specs = contract::all_topic_specs();
  std::set<std::string> names;
  for (const auto& spec : specs) names.emplace(spec.name);
  for (const auto& d : deviations()) {
    ASSERT_TRUE(names.contains(std::string(d.topic))) << d.topic;
    const auto spec =
        *std::find_if(specs.begin(), specs.end(), [&](const auto& s) { return s.name == d.topic; });
    const auto named = roles_named_by(d.publish ? spec.publishers : spec.subscribers);
    EXPECT_EQ(std::count(named.begin(), named.end(), std::string(d.role)), 0)
        << "stale deviation: the catalogue already names " << d.role << " for " << d.topic;
  }
  for (const auto& r : roles()) {
    for (const auto& t : r.publishes)
      EXPECT_TRUE(names.contains(std::string(t))) << r.name << " publishes " << t;
    for (const auto& t : r.subscribes)
      EXPECT_TRUE(names.contains(std::string(t))) << r.name << " reads " << t;
  }
}

TEST(SecurityRoles, TheIssuesLeastPrivilegeRules) {
  EXPECT_EQ(join(allowed("fzm/mobile/drive_cmd", true)), "navigator");
  EXPECT_EQ(join(allowed("fzm/mobile/state", true)), "sim");
  EXPECT_EQ(join(allowed("fzm/mobile/scan", true)), "sim");
  EXPECT_EQ(join(allowed("fzm/mission/plan", true)), "planner");
  // fzm-sim writes the scenario's goals when no planner runs (docs/deploy.md).
  EXPECT_EQ(join(allowed("fzm/nav/local_goal", true)), "planner, sim");
  EXPECT_EQ(join(allowed_publish(*find_role("logger"))), "fzm/logger/status, fzm/system/heartbeat");
  EXPECT_EQ(allowed_subscribe(*find_role("logger")).size(), contract::all_topic_specs().size());
  // The bridge reads everything and says it is ready as a logger does.
  EXPECT_EQ(join(allowed_publish(*find_role("foxglove"))), "fzm/logger/status, fzm/system/heartbeat");
  EXPECT_EQ(allowed_subscribe(*find_role("foxglove")).size(), contract::all_topic_specs().size());
  // Only the navigator writes its tracks.
  EXPECT_EQ(join(allowed("fzm/nav/tracks", true)), "navigator");
  // The planner's geometric level reads them (an obstacle standing in a door, docs/planner.md "Blocked").
  const auto& planner_reads = find_role("planner")->subscribes;
  EXPECT_EQ(std::count(planner_reads.begin(), planner_reads.end(), "fzm/nav/tracks"), 1);
  for (const auto& r : roles())
    EXPECT_EQ(std::count(r.publishes.begin(), r.publishes.end(), "fzm/system/heartbeat"), 1) << r.name;
}

TEST(SecurityRoles, AnUnknownNameInTheCatalogueIsAnError) {
  EXPECT_EQ(join(roles_named_by("fzm-planner (geometric level), fzm-sim (scenario goals)")), "planner, sim");
  EXPECT_THROW(roles_named_by("fzm-sim, fzm-teleport"), std::invalid_argument);
}

TEST(SecurityDocuments, PermissionsGrantExactlyTheRole) {
  const auto now = std::chrono::system_clock::now();
  const Role& nav = *find_role("navigator");
  const std::string xml =
      permissions_xml("nav2", nav, now - std::chrono::hours(1), now + std::chrono::hours(24));
  EXPECT_TRUE(permissions_problems(xml, "nav2", nav, now).empty())
      << join(permissions_problems(xml, "nav2", nav, now));
  // Another role's grant is more than the navigator may.
  const auto sim = permissions_problems(xml, "nav2", *find_role("sim"), now);
  ASSERT_FALSE(sim.empty());
  EXPECT_NE(join(sim).find("fzm/mobile/drive_cmd"), std::string::npos) << join(sim);
  // Another subject, and out of date.
  EXPECT_NE(join(permissions_problems(xml, "fzm-navigator", nav, now)).find("subject_name"),
            std::string::npos);
  EXPECT_NE(join(permissions_problems(xml, "nav2", nav, now + std::chrono::hours(48))).find("expired"),
            std::string::npos);
  EXPECT_TRUE(governance_problems(governance_xml()).empty()) << join(governance_problems(governance_xml()));
  std::string weak = governance_xml();
  weak.replace(weak.find("<rtps_protection_kind>ENCRYPT"), 29, "<rtps_protection_kind>NONE");
  EXPECT_NE(join(governance_problems(weak)).find("rtps_protection_kind"), std::string::npos);
}

class SecurityStore : public ::testing::Test {
 protected:
  void SetUp() override {
    char name[] = "/tmp/fzm-security-test-XXXXXX";
    ASSERT_NE(::mkdtemp(name), nullptr);
    root_ = name;
  }
  void TearDown() override { fs::remove_all(root_); }
  int run_check(std::string& errors) {
    std::ostringstream out;
    std::ostringstream err;
    const int rc = check(root_ / "sec", out, err);
    errors = err.str();
    return rc;
  }
  fs::path root_;
};

TEST_F(SecurityStore, InitAddCheckAndEachTamperingIsNamed) {
  std::ostringstream out;
  std::ostringstream err;
  const fs::path dir = root_ / "sec";
  ASSERT_EQ(init(dir, 30, out, err), 0) << err.str();
  for (const auto& r : roles()) EXPECT_TRUE(fs::exists(Paths{dir}.permissions_p7s(std::string(r.identity))));
  EXPECT_EQ(init(dir, 30, out, err), 1) << "a second init over a CA";
  ASSERT_EQ(add(dir, "nav2", "navigator", 10, out, err), 0) << err.str();
  EXPECT_EQ(add(dir, "nav3", "teleporter", 10, out, err), 2);
  std::string errors;
  ASSERT_EQ(run_check(errors), 0) << errors;
  const Paths paths{dir};

  // A key that is not the certificate's.
  {
    const fs::path saved = root_ / "navigator-key.pem";
    fs::copy_file(paths.key("fzm-navigator"), saved);
    fs::copy_file(paths.key("fzm-sim"), paths.key("fzm-navigator"), fs::copy_options::overwrite_existing);
    EXPECT_EQ(run_check(errors), 1);
    EXPECT_NE(errors.find(paths.key("fzm-navigator").string() + ": is not the key of"), std::string::npos)
        << errors;
    fs::copy_file(saved, paths.key("fzm-navigator"), fs::copy_options::overwrite_existing);
    ASSERT_EQ(run_check(errors), 0) << errors;
  }
  // Permissions edited without signing.
  {
    std::ofstream(paths.permissions_xml("nav2"), std::ios::app) << "<!-- edited -->\n";
    EXPECT_EQ(run_check(errors), 1);
    EXPECT_NE(errors.find(paths.permissions_xml("nav2").string() + ": differs"), std::string::npos) << errors;
  }
  // A navigator's identity with the simulator's grant, signed by the right CA.
  {
    const CaFiles ca{paths.ca_cert(), paths.ca_key()};
    const auto now = std::chrono::system_clock::now();
    sign_document(
        ca,
        permissions_xml("nav2", *find_role("sim"), now - std::chrono::hours(1), now + std::chrono::hours(1)),
        paths.permissions_xml("nav2"), paths.permissions_p7s("nav2"));
    EXPECT_EQ(run_check(errors), 1);
    EXPECT_NE(
        errors.find(paths.permissions_p7s("nav2").string() + ": publish grants more than the role allows"),
        std::string::npos)
        << errors;
  }
  // Permissions signed by another CA.
  {
    const CaFiles other{root_ / "other.pem", root_ / "other.key"};
    make_ca(other, "not-fzm", 5);
    const auto now = std::chrono::system_clock::now();
    sign_document(other,
                  permissions_xml("nav2", *find_role("navigator"), now - std::chrono::hours(1),
                                  now + std::chrono::hours(1)),
                  paths.permissions_xml("nav2"), paths.permissions_p7s("nav2"));
    EXPECT_EQ(run_check(errors), 1);
    EXPECT_NE(errors.find(paths.permissions_p7s("nav2").string() + ": signature does not verify"),
              std::string::npos)
        << errors;
    // A certificate of the other CA, and an expired one of the right CA.
    make_identity(other, "nav2", paths.cert("nav2"), paths.key("nav2"), now - std::chrono::hours(1),
                  now + std::chrono::hours(1));
    make_identity(CaFiles{paths.ca_cert(), paths.ca_key()}, "fzm-arm", paths.cert("fzm-arm"),
                  paths.key("fzm-arm"), now - std::chrono::hours(48), now - std::chrono::hours(24));
    EXPECT_EQ(run_check(errors), 1);
    EXPECT_NE(errors.find(paths.cert("nav2").string() + ": unable to get local issuer certificate"),
              std::string::npos)
        << errors;
    EXPECT_NE(errors.find(paths.cert("fzm-arm").string() + ": certificate has expired"), std::string::npos)
        << errors;
  }
}

}  // namespace
}  // namespace fzm::security
