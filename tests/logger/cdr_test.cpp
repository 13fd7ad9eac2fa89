// The logger's IDL parser and generic CDR codec, checked against the code
// fastddsgen generates for every topic type of the catalogue. No DDS traffic:
// the generated type supports are only used to (de)serialize.
#include <cmath>
#include <limits>
#include <random>
#include <regex>
#include <set>
#include <string>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include "fzm/dds/topics.hpp"
#include "fzm/logger/cdr.hpp"
#include "fzm/logger/contracts.hpp"
#include "random_value.hpp"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
using fzm::logger::contract_registry;
using fzm::logger::decode_cdr;
using fzm::logger::encode_cdr;
using fzm::logger::Value;

std::vector<std::uint8_t> bytes_of(const SerializedPayload_t& p) {
  return {p.data, p.data + p.length};
}

TEST(LoggerContracts, EveryCatalogueTypeIsInTheIdlWithItsKeyness) {
  const auto& registry = contract_registry();
  int count = 0;
  fzm::dds::topics::for_each_topic([&](const auto& topic) {
    const auto* def = registry.find_struct(topic.spec.type_name);
    ASSERT_NE(def, nullptr) << topic.spec.name << ": " << topic.spec.type_name << " not in the IDL text";
    EXPECT_EQ(def->keyed(), topic.spec.keyed) << topic.spec.type_name;
    EXPECT_EQ(def->file, topic.spec.idl_file) << topic.spec.type_name;
    ++count;
  });
  EXPECT_GT(count, 20);
}

TEST(LoggerContracts, EveryTopicTypeTheIdlNamesIsInTheCatalogue) {
  std::set<std::string> catalogue_types;
  std::set<std::string> catalogue_topics;
  fzm::dds::topics::for_each_topic([&](const auto& topic) {
    catalogue_types.emplace(topic.spec.type_name);
    catalogue_topics.emplace(topic.spec.name);
  });
  // A keyed struct exists to be a topic type (one topic, many robots).
  const auto& registry = contract_registry();
  for (const auto& name : registry.struct_names()) {
    if (registry.find_struct(name)->keyed()) {
      EXPECT_EQ(catalogue_types.count(name), 1U) << name << " is keyed but no catalogue topic uses it";
    }
  }
  // Every topic name the IDL comments announce is recorded by the logger.
  const std::regex topic_name(R"(fzm/[a-z_]+/[a-z_]+)");
  int mentioned = 0;
  for (const auto& file : fzm::logger::contract_files()) {
    for (std::sregex_iterator it(file.text.begin(), file.text.end(), topic_name), end; it != end; ++it) {
      EXPECT_EQ(catalogue_topics.count(it->str()), 1U) << file.name << ".idl names " << it->str();
      ++mentioned;
    }
  }
  EXPECT_GT(mentioned, 15);
}

// My encoding must be byte-identical to what the generated code writes, and
// my decoding must give back the value: for every topic type, many values.
TEST(LoggerCdr, RoundTripsEveryTopicTypeThroughTheGeneratedCode) {
  const auto& registry = contract_registry();
  std::mt19937_64 rng(20261214);
  fzm::dds::topics::for_each_topic([&](const auto& topic) {
    using Topic = std::decay_t<decltype(topic)>;
    typename Topic::PubSubType support;
    const std::string type(topic.spec.type_name);
    for (int round = 0; round < 25; ++round) {
      SCOPED_TRACE(type + " round " + std::to_string(round));
      const Value value = fzm::logger::testing::random_value(registry, type, rng);
      const auto mine = encode_cdr(registry, type, value);

      SerializedPayload_t in(static_cast<std::uint32_t>(mine.size()));
      std::copy(mine.begin(), mine.end(), in.data);
      in.length = static_cast<std::uint32_t>(mine.size());
      typename Topic::Type sample;
      ASSERT_TRUE(support.deserialize(&in, &sample));

      SerializedPayload_t out(support.getSerializedSizeProvider(&sample)() + 8);
      ASSERT_TRUE(support.serialize(&sample, &out));
      const auto theirs = bytes_of(out);
      ASSERT_EQ(theirs, mine);

      const auto decoded = decode_cdr(registry, type, theirs.data(), theirs.size());
      ASSERT_TRUE(decoded) << decoded.error;
      EXPECT_EQ(*decoded.value, value);
    }
  });
}

TEST(LoggerCdr, DecodesBigEndianAsFastCdrWritesIt) {
  const auto& registry = contract_registry();
  std::mt19937_64 rng(7);
  fzm::dds::topics::for_each_topic([&](const auto& topic) {
    using Topic = std::decay_t<decltype(topic)>;
    typename Topic::PubSubType support;
    const std::string type(topic.spec.type_name);
    const Value value = fzm::logger::testing::random_value(registry, type, rng);
    const auto le = encode_cdr(registry, type, value);
    SerializedPayload_t in(static_cast<std::uint32_t>(le.size()));
    std::copy(le.begin(), le.end(), in.data);
    in.length = static_cast<std::uint32_t>(le.size());
    typename Topic::Type sample;
    ASSERT_TRUE(support.deserialize(&in, &sample));

    std::vector<char> buffer(le.size() + 64);
    eprosima::fastcdr::FastBuffer fb(buffer.data(), buffer.size());
    eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.serialize_encapsulation();
    sample.serialize(cdr);
    const auto* p = reinterpret_cast<const std::uint8_t*>(buffer.data());
    const std::vector<std::uint8_t> be(p, p + cdr.getSerializedDataLength());
    EXPECT_EQ(be, encode_cdr(registry, type, value, false)) << type;
    const auto decoded = decode_cdr(registry, type, be.data(), be.size());
    ASSERT_TRUE(decoded) << type << ": " << decoded.error;
    EXPECT_EQ(*decoded.value, value) << type;
  });
}

TEST(LoggerCdr, DecodesAGeneratedRangeScanFieldByField) {
  fzm::msg::RangeScan scan;
  scan.robot_id("r1");
  scan.step(42);
  scan.stamp_ns(-5);
  scan.angle_min_rad(-1.5f);
  scan.angle_increment_rad(0.25f);
  scan.range_min_m(0.1f);
  scan.range_max_m(5.0f);
  scan.ranges_m({1.0f, std::numeric_limits<float>::infinity(), 2.5f});
  fzm::msg::RangeScanPubSubType support;
  SerializedPayload_t out(support.getSerializedSizeProvider(&scan)() + 8);
  ASSERT_TRUE(support.serialize(&scan, &out));
  const auto decoded = decode_cdr(contract_registry(), "fzm::msg::RangeScan", out.data, out.length);
  ASSERT_TRUE(decoded) << decoded.error;
  const Value& v = *decoded.value;
  EXPECT_EQ(v.field("robot_id")->s, "r1");
  EXPECT_EQ(v.field("step")->u, 42U);
  EXPECT_EQ(v.field("stamp_ns")->i, -5);
  EXPECT_FLOAT_EQ(static_cast<float>(v.field("angle_min_rad")->f), -1.5f);
  ASSERT_EQ(v.field("ranges_m")->items.size(), 3U);
  EXPECT_TRUE(std::isinf(v.field("ranges_m")->items[1].f));
  EXPECT_DOUBLE_EQ(v.field("ranges_m")->items[2].f, 2.5);
}

TEST(LoggerCdr, MalformedPayloadsAreErrorsNotCrashes) {
  const auto& registry = contract_registry();
  std::mt19937_64 rng(3);
  const std::string type = "fzm::msg::Plan";
  const auto good = encode_cdr(registry, type, fzm::logger::testing::random_value(registry, type, rng));
  for (std::size_t n = 0; n < good.size(); ++n) {
    const auto r = decode_cdr(registry, type, good.data(), n);
    if (n < 4) {
      EXPECT_FALSE(r) << n;
    }
    if (!r) {
      EXPECT_FALSE(r.error.empty());
    }
  }
  auto bad = good;
  bad[1] = 2;  // PL_CDR_BE: not plain CDR
  EXPECT_FALSE(decode_cdr(registry, type, bad.data(), bad.size()));
  EXPECT_FALSE(decode_cdr(registry, "fzm::msg::NoSuchType", good.data(), good.size()));
  // The Clock's mode is an enum with two values: 7 is not one of them.
  fzm::msg::Clock clock;
  fzm::msg::ClockPubSubType support;
  SerializedPayload_t out(support.getSerializedSizeProvider(&clock)() + 8);
  ASSERT_TRUE(support.serialize(&clock, &out));
  std::vector<std::uint8_t> c(out.data, out.data + out.length);
  c[4 + 8 + 8 + 8] = 7;  // step, sim_time_ns, dt_s, then mode
  const auto r = decode_cdr(registry, "fzm::msg::Clock", c.data(), c.size());
  ASSERT_FALSE(r);
  EXPECT_NE(r.error.find("mode"), std::string::npos) << r.error;
}

TEST(LoggerIdl, ErrorsNameTheFileAndLine) {
  fzm::logger::TypeRegistry registry;
  try {
    registry.parse("module m {\nstruct S {\n  Unknown x;\n};\n};\n", "broken");
    FAIL() << "no error";
  } catch (const fzm::logger::IdlError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.idl:3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(registry.parse("struct A { long x[3]; };", "arrays"), fzm::logger::IdlError);
  EXPECT_THROW(registry.parse("struct A { long x; ", "open"), fzm::logger::IdlError);
}

TEST(LoggerIdl, ParsesScopesBoundsAndKeys) {
  fzm::logger::TypeRegistry registry;
  registry.parse(R"(
    module a { enum E { X, Y }; struct P { double v; }; };
    module b {
      /* block
         comment */
      struct S {
        @key string<8> id;
        ::a::P p;
        sequence<a::E, 3> es;
        sequence<string<4>> names;
        unsigned long long big; long long neg; unsigned short us; char c; octet o;
      };
    };
  )",
                 "t");
  const auto* s = registry.find_struct("b::S");
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->fields.size(), 9U);
  EXPECT_TRUE(s->fields[0].key);
  EXPECT_EQ(s->fields[0].type.bound, 8U);
  EXPECT_EQ(s->fields[1].type.name, "a::P");
  EXPECT_EQ(s->fields[2].type.bound, 3U);
  EXPECT_EQ(s->fields[2].type.element->name, "a::E");
  EXPECT_EQ(s->fields[3].type.element->bound, 4U);
  EXPECT_EQ(s->fields[4].type.primitive, fzm::logger::Primitive::kUInt64);
  EXPECT_EQ(s->fields[5].type.primitive, fzm::logger::Primitive::kInt64);
  EXPECT_EQ(s->fields[6].type.primitive, fzm::logger::Primitive::kUInt16);
  EXPECT_TRUE(s->keyed());
  EXPECT_FALSE(registry.find_struct("a::P")->keyed());
}

TEST(LoggerIdl, SelfContainedTextInlinesIncludesOnce) {
  const auto text = fzm::logger::self_contained_idl(fzm::logger::contract_files(), "mission");
  EXPECT_EQ(text.find("#include"), std::string::npos);
  EXPECT_NE(text.find("struct Pose2D"), std::string::npos);
  EXPECT_EQ(text.find("struct Pose2D"), text.rfind("struct Pose2D"));
  fzm::logger::TypeRegistry alone;
  alone.parse(text, "mission");
  EXPECT_NE(alone.find_struct("fzm::msg::Plan"), nullptr);
}

}  // namespace
