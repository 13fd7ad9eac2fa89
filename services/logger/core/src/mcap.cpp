#include "fzm/logger/mcap.hpp"

#include <array>
#include <limits>
#include <stdexcept>

namespace fzm::logger {

namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr std::size_t kMagicSize = 8;

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

template <class U>
void put(std::string& s, U v) {
  for (std::size_t i = 0; i < sizeof(U); ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_str(std::string& s, const std::string& v) {
  put(s, static_cast<std::uint32_t>(v.size()));
  s += v;
}

const std::array<std::uint32_t, 256>& crc_table() {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t size) {
  const auto& table = crc_table();
  const auto* p = static_cast<const std::uint8_t*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
  return ~crc;
}

McapWriter::McapWriter(std::ostream& out, std::string profile, std::size_t chunk_size)
    : out_(out), chunk_size_(chunk_size) {
  emit(std::string(kMagic, kMagicSize));
  std::string body;
  put_str(body, profile);
  put_str(body, "fzm-logger");
  emit(record(kHeader, body));
}

std::string McapWriter::record(std::uint8_t opcode, const std::string& body) {
  std::string r;
  r.push_back(static_cast<char>(opcode));
  put(r, static_cast<std::uint64_t>(body.size()));
  return r + body;
}

void McapWriter::emit(const std::string& bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw std::runtime_error("MCAP: write failed");
  crc_ = crc32(crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
}

std::string McapWriter::schema_record(const Schema& s) {
  std::string b;
  put(b, s.id);
  put_str(b, s.name);
  put_str(b, s.encoding);
  put_str(b, s.data);
  return record(kSchema, b);
}

std::string McapWriter::channel_record(const Channel& c) {
  std::string b;
  put(b, c.id);
  put(b, c.schema_id);
  put_str(b, c.topic);
  put_str(b, c.encoding);
  std::string map;
  for (const auto& [k, v] : c.metadata) {
    put_str(map, k);
    put_str(map, v);
  }
  put_str(b, map);
  return record(kChannel, b);
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  // Schema id 0 means "no schema" in MCAP: ids start at 1.
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  emit(schema_record(s));
  schemas_.push_back(s);
  return s.id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  emit(channel_record(c));
  channels_.push_back(c);
  return c.id;
}

void McapWriter::add_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                             std::uint64_t publish_time, const std::uint8_t* data, std::size_t size) {
  if (chunk_.empty()) {
    chunk_start_ = log_time;
    chunk_end_ = log_time;
  }
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  std::string b;
  put(b, channel_id);
  put(b, sequence);
  put(b, log_time);
  put(b, publish_time);
  b.append(reinterpret_cast<const char*>(data), size);
  chunk_ += record(kMessage, b);
  if (message_count_ == 0) {
    start_time_ = log_time;
    end_time_ = log_time;
  }
  start_time_ = std::min(start_time_, log_time);
  end_time_ = std::max(end_time_, log_time);
  ++message_count_;
  ++counts_[channel_id];
  if (chunk_.size() >= chunk_size_) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  std::string b;
  put(b, chunk_start_);
  put(b, chunk_end_);
  put(b, static_cast<std::uint64_t>(chunk_.size()));
  put(b, crc32(0, chunk_.data(), chunk_.size()));
  put_str(b, "");  // no compression
  put(b, static_cast<std::uint64_t>(chunk_.size()));
  b += chunk_;
  ChunkIndex index{chunk_start_, chunk_end_, offset_, 0, {}, 0, chunk_.size()};
  const auto rec = record(kChunk, b);
  index.length = rec.size();
  emit(rec);
  const auto index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string m;
    put(m, channel);
    std::string arr;
    for (const auto& [t, off] : entries) {
      put(arr, t);
      put(arr, off);
    }
    put(m, static_cast<std::uint32_t>(arr.size()));
    m += arr;
    index.index_offsets[channel] = offset_;
    emit(record(kMessageIndex, m));
  }
  index.index_length = offset_ - index_start;
  chunk_indexes_.push_back(index);
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::finish() {
  if (finished_) return;
  finished_ = true;
  flush_chunk();
  {
    std::string b;
    put(b, crc_);  // CRC of everything before the data end record
    emit(record(kDataEnd, b));
  }
  const auto summary_start = offset_;
  std::uint32_t summary_crc = 0;
  auto emit_summary = [&](const std::string& bytes) {
    summary_crc = crc32(summary_crc, bytes.data(), bytes.size());
    emit(bytes);
  };
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t opcode, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const auto start = offset_;
    for (const auto& r : records) emit_summary(r);
    groups.push_back({opcode, start, offset_ - start});
  };
  std::vector<std::string> recs;
  for (const auto& s : schemas_) recs.push_back(schema_record(s));
  group(kSchema, recs);
  recs.clear();
  for (const auto& c : channels_) recs.push_back(channel_record(c));
  group(kChannel, recs);
  recs.clear();
  {
    std::string b;
    put(b, message_count_);
    put(b, static_cast<std::uint16_t>(schemas_.size()));
    put(b, static_cast<std::uint32_t>(channels_.size()));
    put(b, std::uint32_t{0});  // attachments
    put(b, std::uint32_t{0});  // metadata
    put(b, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put(b, start_time_);
    put(b, end_time_);
    std::string map;
    for (const auto& [channel, n] : counts_) {
      put(map, channel);
      put(map, n);
    }
    put(b, static_cast<std::uint32_t>(map.size()));
    b += map;
    group(kStatistics, {record(kStatistics, b)});
  }
  for (const auto& ci : chunk_indexes_) {
    std::string b;
    put(b, ci.start_time);
    put(b, ci.end_time);
    put(b, ci.offset);
    put(b, ci.length);
    std::string map;
    for (const auto& [channel, off] : ci.index_offsets) {
      put(map, channel);
      put(map, off);
    }
    put(b, static_cast<std::uint32_t>(map.size()));
    b += map;
    put(b, ci.index_length);
    put_str(b, "");
    put(b, ci.size);  // compressed size = uncompressed: no compression
    put(b, ci.size);
    recs.push_back(record(kChunkIndex, b));
  }
  group(kChunkIndex, recs);
  const auto offsets_start = offset_;
  for (const auto& g : groups) {
    std::string b;
    put(b, g.opcode);
    put(b, g.start);
    put(b, g.length);
    emit_summary(record(kSummaryOffset, b));
  }
  // Footer: the summary CRC covers the summary through the footer's own
  // offset fields (everything before summary_crc).
  std::string footer;
  footer.push_back(static_cast<char>(kFooter));
  put(footer, std::uint64_t{8 + 8 + 4});
  put(footer, summary_start);
  put(footer, offsets_start);
  summary_crc = crc32(summary_crc, footer.data(), footer.size());
  put(footer, summary_crc);
  emit(footer);
  emit(std::string(kMagic, kMagicSize));
  out_.flush();
}

}  // namespace fzm::logger
