#pragma once
/// @file
/// The DDS Security documents Fast DDS's builtin Access-Permissions plugin
/// reads (OMG DDS Security 1.1, §9.4): the domain governance and one
/// permissions document per identity, as text, and the checks `fzm security
/// check` applies to their signed content. No DDS, no cryptography (signing
/// and verifying are openssl's: store.hpp).

#include <chrono>
#include <string>
#include <vector>

#include "fzm/security/roles.hpp"

namespace fzm::security {

using TimePoint = std::chrono::system_clock::time_point;

// The domain ids the documents cover: every id fzm uses (0 to
// fzm::dds::kMaxDomainId, the tests' leased ids among them).
inline constexpr int kFirstDomain = 0;
inline constexpr int kLastDomain = 232;

// The topic expression of the governance's one topic rule: every fzm topic.
inline constexpr std::string_view kTopicExpression = "fzm/*";

// "CN=<identity>": the subject of an identity's certificate and its grant.
std::string subject_of(const std::string& identity);

// The governance: no unauthenticated participants, join access control,
// discovery, liveliness and every RTPS message encrypted, and for the fzm/*
// topics read and write access control with data and metadata encrypted.
std::string governance_xml();

// One grant for `identity` (subject CN=identity) valid over [from, to]:
// publish and subscribe exactly the role's topics, default DENY.
std::string permissions_xml(const std::string& identity, const Role& role, TimePoint from, TimePoint to);

// What is wrong with a governance document's content; empty when nothing.
std::vector<std::string> governance_problems(const std::string& xml);

// What is wrong with a permissions document's content for `identity` with
// `role` at `now`: the subject, the dates, the domains, the default, and the
// topics granted against the role's allow-list (each missing or extra topic
// named). Empty when nothing.
std::vector<std::string> permissions_problems(const std::string& xml, const std::string& identity,
                                              const Role& role, TimePoint now);

// "2026-12-23T21:00:00" (UTC), the documents' date format.
std::string xml_time(TimePoint t);

}  // namespace fzm::security
