// ${VAR} in Fast DDS profiles (fzm/dds/profile.hpp).
#include "fzm/dds/profile.hpp"

#include <gtest/gtest.h>

#include <map>

namespace fzm::dds {
namespace {

Lookup table(std::map<std::string, std::string> values) {
  return [values](const std::string& name) -> std::optional<std::string> {
    const auto it = values.find(name);
    if (it == values.end()) return std::nullopt;
    return it->second;
  };
}

TEST(ExpandVariables, ReplacesEachVariableAndKeepsTheRest) {
  EXPECT_EQ(expand_variables("<address>${FZM_IP}</address><port>${PORT}</port>",
                             table({{"FZM_IP", "10.77.0.2"}, {"PORT", "11811"}})),
            "<address>10.77.0.2</address><port>11811</port>");
  EXPECT_EQ(expand_variables("cost: $5, ${A}$", table({{"A", "x"}})), "cost: $5, x$");
  EXPECT_EQ(expand_variables("", table({})), "");
}

TEST(ExpandVariables, FallbackWhenUnsetOrEmpty) {
  EXPECT_EQ(expand_variables("${PORT:-11811}", table({})), "11811");
  EXPECT_EQ(expand_variables("${PORT:-11811}", table({{"PORT", ""}})), "11811");
  EXPECT_EQ(expand_variables("${PORT:-11811}", table({{"PORT", "5"}})), "5");
  EXPECT_EQ(expand_variables("${PORT:-}", table({})), "");
  // A fallback is itself expanded.
  EXPECT_EQ(expand_variables("${BACKUP:-${SERVER}}:${P:-1}", table({{"SERVER", "10.0.0.1"}})), "10.0.0.1:1");
  EXPECT_EQ(expand_variables("${BACKUP:-${SERVER}}", table({{"BACKUP", "10.0.0.9"}})), "10.0.0.9");
  EXPECT_THROW((void)expand_variables("${BACKUP:-${SERVER}}", table({})), ProfileError);
}

TEST(ExpandVariables, AnUnsetVariableIsNamedWithItsLine) {
  try {
    (void)expand_variables("<a/>\n<b>${FZM_DISCOVERY_SERVER}</b>", table({}));
    FAIL() << "expanded an unset variable";
  } catch (const ProfileError& e) {
    EXPECT_STREQ(e.what(), "line 2: ${FZM_DISCOVERY_SERVER} is not set (and has no :-default)");
  }
}

TEST(ExpandVariables, MalformedReferencesAreRefused) {
  EXPECT_THROW((void)expand_variables("${UNTERMINATED", table({})), ProfileError);
  EXPECT_THROW((void)expand_variables("${}", table({})), ProfileError);
  EXPECT_THROW((void)expand_variables("${9LIVES}", table({{"9LIVES", "x"}})), ProfileError);
  EXPECT_THROW((void)expand_variables("${A B}", table({})), ProfileError);
}

}  // namespace
}  // namespace fzm::dds
