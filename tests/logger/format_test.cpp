// Text forms (YAML-like, JSON, CSV) and the MCAP writer's framing, no DDS.
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "fzm/logger/contracts.hpp"
#include "fzm/logger/format.hpp"
#include "fzm/logger/mcap.hpp"

namespace {

using namespace fzm::logger;

Value scalar(Value::Kind kind, Primitive p) {
  Value v;
  v.kind = kind;
  v.primitive = p;
  return v;
}

Value range_scan() {
  Value v;
  v.kind = Value::Kind::kStruct;
  Value id = scalar(Value::Kind::kString, Primitive::kChar);
  id.s = "r\"1";
  Value step = scalar(Value::Kind::kUInt, Primitive::kUInt64);
  step.u = 18446744073709551615ULL;
  Value ranges;
  ranges.kind = Value::Kind::kSequence;
  for (double f : {1.0, std::numeric_limits<double>::infinity(), 0.1}) {
    Value r = scalar(Value::Kind::kFloat, Primitive::kFloat32);
    r.f = static_cast<double>(static_cast<float>(f));
    ranges.items.push_back(r);
  }
  Value pose;
  pose.kind = Value::Kind::kStruct;
  Value x = scalar(Value::Kind::kFloat, Primitive::kFloat64);
  x.f = -2.5;
  pose.fields.emplace_back("x_m", x);
  v.fields.emplace_back("robot_id", id);
  v.fields.emplace_back("step", step);
  v.fields.emplace_back("pose", pose);
  v.fields.emplace_back("ranges_m", ranges);
  return v;
}

TEST(LoggerFormat, YamlLikeEchoText) {
  std::ostringstream out;
  write_yaml(out, range_scan());
  EXPECT_EQ(out.str(),
            "robot_id: \"r\\\"1\"\n"
            "step: 18446744073709551615\n"
            "pose:\n"
            "  x_m: -2.5\n"
            "ranges_m: [1.0, inf, 0.1]\n");
}

TEST(LoggerFormat, JsonKeepsFloat32ShortestAndNonFiniteAsStrings) {
  std::ostringstream out;
  write_json(out, range_scan());
  EXPECT_EQ(
      out.str(),
      R"({"robot_id":"r\"1","step":18446744073709551615,"pose":{"x_m":-2.5},"ranges_m":[1.0,"inf",0.1]})");
}

TEST(LoggerFormat, CsvColumnsFollowTheLongestSequence) {
  CsvLayout layout;
  auto a = range_scan();
  auto b = range_scan();
  b.fields[3].second.items.resize(1);
  layout.add(b);
  layout.add(a);
  const auto header = layout.header();
  const std::vector<std::string> expected{"robot_id",    "step",        "pose.x_m",
                                          "ranges_m[0]", "ranges_m[1]", "ranges_m[2]"};
  EXPECT_EQ(header, expected);
  const auto row = layout.row(b);
  ASSERT_EQ(row.size(), header.size());
  EXPECT_EQ(row[0], "\"r\"\"1\"");
  EXPECT_EQ(row[3], "1.0");
  EXPECT_EQ(row[4], "");
  EXPECT_EQ(layout.row(a)[4], "inf");
  EXPECT_EQ(csv_cell("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_cell("plain"), "plain");
}

TEST(LoggerMcap, Crc32IsZlibs) {
  const char* check = "123456789";
  EXPECT_EQ(crc32(0, check, 9), 0xCBF43926U);
  EXPECT_EQ(crc32(crc32(0, check, 4), check + 4, 5), 0xCBF43926U);
}

TEST(LoggerMcap, FileStartsAndEndsWithMagicAndFooterPointsAtSummary) {
  std::ostringstream out;
  McapWriter w(out, "", 64);
  const auto s = w.add_schema("m::A", "omgidl", "module m { struct A { long x; }; };");
  const auto c = w.add_channel(s, "t/a", "cdr", {{"qos", "reliable"}});
  const std::uint8_t data[8] = {0, 1, 0, 0, 7, 0, 0, 0};
  for (std::uint32_t i = 0; i < 20; ++i) w.add_message(c, i + 1, 100 + i, 50 + i, data, sizeof data);
  w.finish();
  const auto bytes = out.str();
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(bytes.size(), 16U + 29U);
  EXPECT_EQ(bytes.substr(0, 8), magic);
  EXPECT_EQ(bytes.substr(bytes.size() - 8), magic);
  const auto footer = bytes.size() - 8 - 29;
  EXPECT_EQ(static_cast<unsigned char>(bytes[footer]), 0x02);
  std::uint64_t summary_start = 0;
  for (int i = 7; i >= 0; --i) {
    summary_start =
        (summary_start << 8) | static_cast<unsigned char>(bytes[footer + 9 + static_cast<std::size_t>(i)]);
  }
  ASSERT_LT(summary_start, footer);
  EXPECT_EQ(static_cast<unsigned char>(bytes[summary_start]), 0x03) << "summary starts with the schemas";
  // 20 messages of 8 bytes in chunks of 64 bytes: several chunk records.
  std::size_t chunks = 0;
  for (std::size_t pos = 8; pos < summary_start;) {
    const auto op = static_cast<unsigned char>(bytes[pos]);
    std::uint64_t len = 0;
    for (int i = 7; i >= 0; --i)
      len = (len << 8) | static_cast<unsigned char>(bytes[pos + 1 + static_cast<std::size_t>(i)]);
    if (op == 0x06) ++chunks;
    pos += 9 + len;
  }
  EXPECT_GE(chunks, 3U);
}

}  // namespace
