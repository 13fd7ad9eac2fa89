#include "fzm/logger/readback.hpp"

#include <ctime>
#include <ostream>
#include <stdexcept>

#include "fzm/logger/format.hpp"
#include "fzm/logger/mcap.hpp"
#include "fzm/logger/select.hpp"

namespace fzm::logger {

StoredDecoders::StoredDecoders(const std::vector<TypeInfo>& types) {
  for (const auto& t : types) {
    TypeRegistry r;
    try {
      r.parse(t.idl_text, t.idl_file);
    } catch (const IdlError& e) {
      throw IdlError("stored IDL of " + t.name + ": " + e.what());
    }
    registries_.emplace(t.name, std::move(r));
  }
}

const TypeRegistry* StoredDecoders::registry(const std::string& type_name) const {
  auto it = registries_.find(type_name);
  return it == registries_.end() ? nullptr : &it->second;
}

DecodeResult StoredDecoders::decode(const std::string& type_name, const std::uint8_t* data,
                                    std::size_t size) const {
  const auto* r = registry(type_name);
  if (r == nullptr) {
    DecodeResult out;
    out.error = "no stored IDL for " + type_name;
    return out;
  }
  return decode_cdr(*r, type_name, data, size);
}

std::string guid_text(const Guid& guid) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < guid.size(); ++i) {
    if (i == 12) out += '.';
    out += digits[guid[i] >> 4];
    out += digits[guid[i] & 15];
  }
  return out;
}

std::string iso_time(std::int64_t ns) {
  const std::time_t secs = static_cast<std::time_t>(ns / 1'000'000'000);
  auto frac = ns % 1'000'000'000;
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[96];
  std::snprintf(out, sizeof out, "%s.%09lldZ", buf, static_cast<long long>(frac < 0 ? -frac : frac));
  return out;
}

void write_info(LogFile& log, std::ostream& out) {
  const auto& meta = log.meta();
  auto get = [&](const char* k) -> std::string {
    auto it = meta.find(k);
    return it == meta.end() ? std::string() : it->second;
  };
  out << "file:     " << log.path() << "\n";
  out << "label:    " << get("label") << "\n";
  out << "part:     " << get("part") << "\n";
  std::optional<std::int64_t> first, last;
  std::uint64_t samples = 0, lost = 0;
  for (const auto& t : log.topics()) {
    samples += t.samples;
    lost += t.lost;
    if (t.first_ns && (!first || *t.first_ns < *first)) first = t.first_ns;
    if (t.last_ns && (!last || *t.last_ns > *last)) last = t.last_ns;
  }
  if (first && last) {
    out << "start:    " << iso_time(*first) << "\n";
    out << "end:      " << iso_time(*last) << "\n";
    char d[64];
    std::snprintf(d, sizeof d, "%.3f s", static_cast<double>(*last - *first) * 1e-9);
    out << "duration: " << d << "\n";
  }
  out << "closed:   " << (meta.count("ended_ns") != 0 ? "yes" : "no (the logger did not stop cleanly)")
      << "\n";
  out << "samples:  " << samples << "\n";
  out << "lost:     " << lost << "\n";
  out << "types:    " << log.types().size() << "\n";
  out << "topics:\n";
  std::size_t width = 0;
  for (const auto& t : log.topics()) width = std::max(width, t.info.name.size());
  for (const auto& t : log.topics()) {
    char line[768];
    double rate = 0;
    if (t.first_ns && t.last_ns && *t.last_ns > *t.first_ns && t.samples > 1) {
      rate = static_cast<double>(t.samples - 1) / (static_cast<double>(*t.last_ns - *t.first_ns) * 1e-9);
    }
    std::snprintf(line, sizeof line, "  %-*s %10llu samples %6llu lost %10.1f Hz  %s  [%s]\n",
                  static_cast<int>(width), t.info.name.c_str(), static_cast<unsigned long long>(t.samples),
                  static_cast<unsigned long long>(t.lost), rate, t.info.type_name.c_str(),
                  t.info.qos.c_str());
    out << line;
  }
}

namespace {

const StoredTopic& require_topic(LogFile& log, const std::string& topic) {
  if (const auto* t = log.find_topic(topic)) return *t;
  std::string known;
  for (const auto& t : log.topics()) known += (known.empty() ? "" : ", ") + t.info.name;
  throw std::invalid_argument(log.path() + ": no topic '" + topic + "' (recorded: " + known + ")");
}

// `progress` is told done + this pass's samples of `total`.
template <class F>
ExportCounts for_each_decoded(LogFile& log, const StoredTopic& topic, std::uint64_t limit, F&& f,
                              const ExportProgress& progress = {}, std::uint64_t done = 0,
                              std::uint64_t total = 0) {
  StoredDecoders decoders(log.types());
  ExportCounts counts;
  log.for_each_sample({topic.id}, [&](const StoredSample& s) {
    auto decoded = decoders.decode(topic.info.type_name, s.data, s.size);
    ++counts.samples;
    if (!decoded) ++counts.undecodable;
    f(s, decoded);
    if (progress) progress(done + counts.samples, total);
    return limit == 0 || counts.samples < limit;
  });
  return counts;
}

}  // namespace

ExportCounts echo_topic(LogFile& log, const std::string& topic, std::ostream& out, std::uint64_t limit) {
  const auto& t = require_topic(log, topic);
  return for_each_decoded(log, t, limit, [&](const StoredSample& s, const DecodeResult& d) {
    out << "--- # " << iso_time(s.log_time_ns) << " seq " << s.sequence_number << " writer "
        << guid_text(s.writer_guid) << "\n";
    if (d) {
      write_yaml(out, *d.value);
    } else {
      out << "# undecodable: " << d.error << "\n";
    }
  });
}

ExportCounts export_json(LogFile& log, const std::string& topic, std::ostream& out,
                         const ExportProgress& progress) {
  const auto& t = require_topic(log, topic);
  bool first = true;
  out << "[\n";
  auto counts = for_each_decoded(
      log, t, 0,
      [&](const StoredSample& s, const DecodeResult& d) {
        if (!d) return;
        out << (first ? "" : ",\n") << "{\"log_time_ns\":" << s.log_time_ns
            << ",\"source_time_ns\":" << s.source_time_ns << ",\"writer_guid\":\"" << guid_text(s.writer_guid)
            << "\",\"sequence_number\":" << s.sequence_number << ",\"data\":";
        write_json(out, *d.value);
        out << '}';
        first = false;
      },
      progress, 0, t.samples);
  out << (first ? "" : "\n") << "]\n";
  return counts;
}

ExportCounts export_csv(LogFile& log, const std::string& topic, std::ostream& out,
                        const ExportProgress& progress) {
  const auto& t = require_topic(log, topic);
  CsvLayout layout;
  // Two passes (the columns, then the rows): 2 x the samples to do.
  for_each_decoded(
      log, t, 0,
      [&](const StoredSample&, const DecodeResult& d) {
        if (d) layout.add(*d.value);
      },
      progress, 0, 2 * t.samples);
  out << "log_time_ns,source_time_ns,writer_guid,sequence_number";
  for (const auto& h : layout.header()) out << ',' << csv_cell(h);
  out << '\n';
  return for_each_decoded(
      log, t, 0,
      [&](const StoredSample& s, const DecodeResult& d) {
        if (!d) return;
        out << s.log_time_ns << ',' << s.source_time_ns << ',' << guid_text(s.writer_guid) << ','
            << s.sequence_number;
        for (const auto& c : layout.row(*d.value)) out << ',' << c;
        out << '\n';
      },
      progress, t.samples, 2 * t.samples);
}

ExportCounts export_mcap(LogFile& log, const std::vector<std::string>& include,
                         const std::vector<std::string>& exclude, std::ostream& out,
                         const ExportProgress& progress) {
  McapWriter mcap(out, "");
  std::map<std::string, std::uint16_t> schema_ids;
  std::map<std::int64_t, std::uint16_t> channel_ids;
  std::map<std::int64_t, std::uint32_t> sequences;
  std::vector<std::int64_t> selected;
  std::uint64_t total = 0;
  for (const auto& t : log.topics()) {
    if (t.samples == 0 || !topic_selected(t.info.name, include, exclude)) continue;
    const auto* type = log.find_type(t.info.type_name);
    if (type == nullptr) throw std::invalid_argument(log.path() + ": no stored IDL for " + t.info.type_name);
    auto [it, fresh] = schema_ids.try_emplace(type->name, 0);
    if (fresh) it->second = mcap.add_schema(type->name, "omgidl", type->idl_text);
    channel_ids[t.id] =
        mcap.add_channel(it->second, t.info.name, "cdr", {{"qos", t.info.qos}, {"type", t.info.type_name}});
    selected.push_back(t.id);
    total += t.samples;
  }
  ExportCounts counts;
  if (!selected.empty()) {
    log.for_each_sample(selected, [&](const StoredSample& s) {
      mcap.add_message(channel_ids.at(s.topic_id), ++sequences[s.topic_id],
                       static_cast<std::uint64_t>(s.log_time_ns),
                       static_cast<std::uint64_t>(s.source_time_ns), s.data, s.size);
      ++counts.samples;
      if (progress) progress(counts.samples, total);
      return true;
    });
  }
  mcap.finish();
  return counts;
}

}  // namespace fzm::logger
