// Writes a recording holding random samples of every catalogue topic type
// (serialized by the generated code), exports it with `export_mcap`, and
// writes the values that were published as JSON for check_mcap.mjs, which
// reads the MCAP back with the official TypeScript libraries.
//
//   fzm-logger-mcap-fixture DIR   ->  DIR/all.db, DIR/all.mcap, DIR/expected.json
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "fzm/dds/topics.hpp"
#include "fzm/logger/contracts.hpp"
#include "fzm/logger/endpoints.hpp"
#include "fzm/logger/format.hpp"
#include "fzm/logger/readback.hpp"
#include "random_value.hpp"

namespace {

using namespace fzm::logger;

// Integers as strings (64-bit safe in JS), doubles exactly, enums by index.
void expected_json(std::ostream& out, const Value& v) {
  switch (v.kind) {
    case Value::Kind::kStruct: {
      out << '{';
      for (std::size_t i = 0; i < v.fields.size(); ++i) {
        out << (i ? "," : "") << json_string(v.fields[i].first) << ':';
        expected_json(out, v.fields[i].second);
      }
      out << '}';
      return;
    }
    case Value::Kind::kSequence:
      out << '[';
      for (std::size_t i = 0; i < v.items.size(); ++i) {
        if (i) out << ',';
        expected_json(out, v.items[i]);
      }
      out << ']';
      return;
    case Value::Kind::kBool:
      out << (v.b ? "true" : "false");
      return;
    case Value::Kind::kInt:
      out << '"' << v.i << '"';
      return;
    case Value::Kind::kUInt:
      out << '"' << v.u << '"';
      return;
    case Value::Kind::kEnum:
      out << v.enum_index;
      return;
    case Value::Kind::kString:
      out << json_string(v.s);
      return;
    case Value::Kind::kFloat: {
      if (std::isnan(v.f)) {
        out << "\"nan\"";
      } else if (std::isinf(v.f)) {
        out << (v.f > 0 ? "\"inf\"" : "\"-inf\"");
      } else {
        char buf[64];
        auto r = std::to_chars(buf, buf + sizeof buf, v.f);  // the exact double
        out << std::string(buf, r.ptr);
      }
      return;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fzm-logger-mcap-fixture DIR\n";
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path dir = argv[1];
  fs::create_directories(dir);
  fs::remove(dir / "all.db");
  std::vector<TopicInfo> topics;
  for (const auto& t : catalogue_topics()) topics.push_back(t.info);
  StoreOptions options;
  options.path = (dir / "all.db").string();
  options.label = "mcap fixture";
  std::mt19937_64 rng(4242);
  std::ofstream expected(dir / "expected.json");
  expected << "{\n";
  {
    StoreWriter store(options, topics, types_for(topics));
    std::int64_t t = 1'700'000'000'000'000'000;
    std::uint32_t index = 0;
    bool first_topic = true;
    fzm::dds::topics::for_each_topic([&](const auto& topic) {
      using Topic = std::decay_t<decltype(topic)>;
      typename Topic::PubSubType support;
      const std::string type(topic.spec.type_name);
      expected << (first_topic ? "" : ",\n") << json_string(std::string(topic.spec.name)) << ": [";
      first_topic = false;
      for (int k = 0; k < 4; ++k) {
        const Value value = fzm::logger::testing::random_value(contract_registry(), type, rng);
        // Published as the generated code serializes it.
        const auto mine = encode_cdr(contract_registry(), type, value);
        eprosima::fastrtps::rtps::SerializedPayload_t in(static_cast<std::uint32_t>(mine.size()));
        std::copy(mine.begin(), mine.end(), in.data);
        in.length = static_cast<std::uint32_t>(mine.size());
        typename Topic::Type sample;
        support.deserialize(&in, &sample);
        eprosima::fastrtps::rtps::SerializedPayload_t out(support.getSerializedSizeProvider(&sample)() + 8);
        support.serialize(&sample, &out);
        Sample s;
        s.topic = index;
        s.log_time_ns = t += 1'000'000;
        s.source_time_ns = t - 500;
        s.writer_guid[15] = static_cast<std::uint8_t>(index);
        s.sequence_number = static_cast<std::uint64_t>(k + 1);
        s.data.assign(out.data, out.data + out.length);
        store.push(std::move(s));
        expected << (k ? "," : "") << "\n  {\"log_time\": \"" << t << "\", \"value\": ";
        expected_json(expected, value);
        expected << "}";
      }
      expected << "]";
      ++index;
    });
    store.close();
  }
  expected << "\n}\n";
  LogFile log(options.path);
  std::ofstream mcap(dir / "all.mcap", std::ios::binary | std::ios::trunc);
  // The progress callback (fzm log export's line): once per sample, in
  // order, ending at the total.
  std::uint64_t calls = 0, last_done = 0, last_total = 0;
  bool in_order = true;
  const auto counts = export_mcap(log, {}, {}, mcap, [&](std::uint64_t done, std::uint64_t total) {
    in_order = in_order && done == last_done + 1;
    ++calls;
    last_done = done;
    last_total = total;
  });
  std::cout << "exported " << counts.samples << " messages to " << (dir / "all.mcap").string() << "\n";
  if (!in_order || calls != counts.samples || last_done != last_total || last_total != counts.samples) {
    std::cerr << "progress: " << calls << " calls, last " << last_done << " of " << last_total << "\n";
    return 1;
  }
  return counts.samples == 4 * topics.size() ? 0 : 1;
}
