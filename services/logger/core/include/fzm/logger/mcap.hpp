#pragma once
// A minimal MCAP writer (https://mcap.dev/spec): header, schemas, channels,
// messages in uncompressed chunks with message indexes, then the summary
// section (schemas, channels, statistics, chunk indexes), summary offsets
// and the footer, with every CRC filled in. Enough for Foxglove and the
// official MCAP readers, indexed or streaming.

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace fzm::logger {

// CRC-32 (IEEE 802.3, as zlib's crc32) continuing from `crc`.
std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t size);

class McapWriter {
 public:
  // Writes the magic and header at once. `chunk_size`: uncompressed bytes
  // of messages per chunk before a new one starts.
  McapWriter(std::ostream& out, std::string profile, std::size_t chunk_size = 1 << 20);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  void add_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                   std::uint64_t publish_time, const std::uint8_t* data, std::size_t size);
  // Closes the last chunk and writes data end, summary and footer. Call once.
  void finish();

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, size;
  };

  void emit(const std::string& bytes);
  void flush_chunk();
  static std::string record(std::uint8_t opcode, const std::string& body);
  static std::string schema_record(const Schema& s);
  static std::string channel_record(const Channel& c);

  std::ostream& out_;
  std::size_t chunk_size_;
  std::uint64_t offset_ = 0;
  std::uint32_t crc_ = 0;  // of everything emitted so far
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::string chunk_;  // records of the open chunk
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>>
      chunk_index_;  // channel -> (time, offset)
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  bool finished_ = false;
};

}  // namespace fzm::logger
