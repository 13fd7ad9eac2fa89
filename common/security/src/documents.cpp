#include "fzm/security/documents.hpp"
#include "text.hpp"

#include <ctime>
#include <set>
#include <sstream>

namespace fzm::security {
namespace {

using detail::trimmed;

// The inner text of every <tag ...>...</tag> in `xml`, in order (documents
// are the plain XML this file writes: no CDATA, no nesting of a tag in itself).
std::vector<std::string> elements(const std::string& xml, const std::string& tag) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while ((at = xml.find("<" + tag, at)) != std::string::npos) {
    const std::size_t after = at + 1 + tag.size();
    if (after >= xml.size() || (xml[after] != '>' && xml[after] != ' ' && xml[after] != '\n')) {
      at = after;
      continue;
    }
    const std::size_t open_end = xml.find('>', after);
    if (open_end == std::string::npos) break;
    const std::size_t close = xml.find("</" + tag + ">", open_end);
    if (close == std::string::npos) break;
    out.push_back(xml.substr(open_end + 1, close - open_end - 1));
    at = close;
  }
  return out;
}

std::string first(const std::string& xml, const std::string& tag) {
  const auto all = elements(xml, tag);
  return all.empty() ? std::string{} : trimmed(all.front());
}

std::string domains_xml(const std::string& indent) {
  std::ostringstream o;
  o << indent << "<domains>\n"
    << indent << "  <id_range><min>" << kFirstDomain << "</min><max>" << kLastDomain << "</max></id_range>\n"
    << indent << "</domains>\n";
  return o.str();
}

void topics_xml(std::ostringstream& o, const char* kind, const std::vector<std::string>& topics) {
  if (topics.empty()) return;
  o << "        <" << kind << ">\n          <topics>\n";
  for (const auto& t : topics) o << "            <topic>" << t << "</topic>\n";
  o << "          </topics>\n        </" << kind << ">\n";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Topics granted under every <kind> section of `grant`.
std::set<std::string> granted(const std::string& grant, const std::string& kind) {
  std::set<std::string> out;
  for (const auto& section : elements(grant, kind))
    for (const auto& topic : elements(section, "topic")) out.insert(trimmed(topic));
  return out;
}

void compare(std::vector<std::string>& problems, const char* kind, const std::set<std::string>& got,
             const std::vector<std::string>& want) {
  const std::set<std::string> expected(want.begin(), want.end());
  std::vector<std::string> missing;
  std::vector<std::string> extra;
  for (const auto& t : expected)
    if (!got.contains(t)) missing.push_back(t);
  for (const auto& t : got)
    if (!expected.contains(t)) extra.push_back(t);
  if (!extra.empty())
    problems.push_back(std::string(kind) + " grants more than the role allows: " + join(extra));
  if (!missing.empty())
    problems.push_back(std::string(kind) + " lacks what the role needs: " + join(missing));
}

}  // namespace

std::string subject_of(const std::string& identity) {
  return "CN=" + identity;
}

std::string xml_time(TimePoint t) {
  const std::time_t c = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&c, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string governance_xml() {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<!-- fuzzymotion's domain governance, written by `fzm security init` (docs/deploy.md). -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
    << "     xsi:noNamespaceSchemaLocation=\"omg_shared_ca_domain_governance.xsd\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n"
    << domains_xml("      ")
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n"
    << "        <topic_rule>\n"
    << "          <topic_expression>" << kTopicExpression << "</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
    << "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
    << "        </topic_rule>\n"
    << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return o.str();
}

std::string permissions_xml(const std::string& identity, const Role& role, TimePoint from, TimePoint to) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<!-- Permissions of identity " << identity << ", role " << role.name
    << ", written by `fzm security` from the topic catalogue (docs/deploy.md). -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
    << "     xsi:noNamespaceSchemaLocation=\"omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n"
    << "    <grant name=\"" << identity << "\">\n"
    << "      <subject_name>" << subject_of(identity) << "</subject_name>\n"
    << "      <validity>\n"
    << "        <not_before>" << xml_time(from) << "</not_before>\n"
    << "        <not_after>" << xml_time(to) << "</not_after>\n"
    << "      </validity>\n"
    << "      <allow_rule>\n"
    << domains_xml("        ");
  topics_xml(o, "publish", allowed_publish(role));
  topics_xml(o, "subscribe", allowed_subscribe(role));
  o << "      </allow_rule>\n"
    << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return o.str();
}

std::vector<std::string> governance_problems(const std::string& xml) {
  std::vector<std::string> p;
  const auto rules = elements(xml, "domain_rule");
  if (rules.size() != 1) {
    p.push_back("expected one <domain_rule>, found " + std::to_string(rules.size()));
    return p;
  }
  const std::string& rule = rules.front();
  const std::pair<const char*, const char*> wanted[] = {
      {"allow_unauthenticated_participants", "false"},
      {"enable_join_access_control", "true"},
      {"discovery_protection_kind", "ENCRYPT"},
      {"liveliness_protection_kind", "ENCRYPT"},
      {"rtps_protection_kind", "ENCRYPT"},
  };
  for (const auto& [tag, value] : wanted) {
    const std::string got = first(rule, tag);
    if (got != value) p.push_back(std::string(tag) + " is '" + got + "', must be " + value);
  }
  bool covered = false;
  for (const auto& topic_rule : elements(rule, "topic_rule")) {
    if (first(topic_rule, "topic_expression") != kTopicExpression) continue;
    covered = true;
    const std::pair<const char*, const char*> topic_wanted[] = {
        {"enable_discovery_protection", "true"}, {"enable_read_access_control", "true"},
        {"enable_write_access_control", "true"}, {"metadata_protection_kind", "ENCRYPT"},
        {"data_protection_kind", "ENCRYPT"},
    };
    for (const auto& [tag, value] : topic_wanted) {
      const std::string got = first(topic_rule, tag);
      if (got != value)
        p.push_back(std::string("topic rule fzm/*: ") + tag + " is '" + got + "', must be " + value);
    }
  }
  if (!covered) p.push_back("no topic rule for fzm/*");
  return p;
}

std::vector<std::string> permissions_problems(const std::string& xml, const std::string& identity,
                                              const Role& role, TimePoint now) {
  std::vector<std::string> p;
  const auto grants = elements(xml, "grant");
  if (grants.size() != 1) {
    p.push_back("expected one <grant>, found " + std::to_string(grants.size()));
    return p;
  }
  const std::string& g = grants.front();
  if (const auto s = first(g, "subject_name"); s != subject_of(identity))
    p.push_back("subject_name is '" + s + "', the certificate's is " + subject_of(identity));
  const std::string nb = first(g, "not_before");
  const std::string na = first(g, "not_after");
  const std::string n = xml_time(now);  // the format orders as text
  if (nb.empty() || na.empty()) p.push_back("no validity dates");
  if (!nb.empty() && n < nb) p.push_back("not valid before " + nb + " (UTC)");
  if (!na.empty() && n > na) p.push_back("expired at " + na + " (UTC)");
  if (first(g, "default") != "DENY") p.push_back("default is '" + first(g, "default") + "', must be DENY");
  if (!elements(g, "deny_rule").empty()) p.push_back("has a deny_rule (fzm writes allow rules only)");
  const auto rules = elements(g, "allow_rule");
  if (rules.size() != 1) {
    p.push_back("expected one <allow_rule>, found " + std::to_string(rules.size()));
    return p;
  }
  if (first(rules.front(), "min") != std::to_string(kFirstDomain) ||
      first(rules.front(), "max") != std::to_string(kLastDomain)) {
    p.push_back("domains are not " + std::to_string(kFirstDomain) + ".." + std::to_string(kLastDomain));
  }
  if (!elements(rules.front(), "partitions").empty()) p.push_back("names partitions (fzm uses none)");
  compare(p, "publish", granted(rules.front(), "publish"), allowed_publish(role));
  compare(p, "subscribe", granted(rules.front(), "subscribe"), allowed_subscribe(role));
  return p;
}

}  // namespace fzm::security
