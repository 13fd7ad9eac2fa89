#pragma once
// Reading a recording back: `fzm log info|echo|export`. Decoding uses the
// IDL text stored in the file itself, so a recording stays readable after
// the contracts change.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "fzm/logger/cdr.hpp"
#include "fzm/logger/store.hpp"

namespace fzm::logger {

// One type registry per stored type (each type's text is self-contained).
class StoredDecoders {
 public:
  // Throws IdlError naming the type when a stored text does not parse.
  explicit StoredDecoders(const std::vector<TypeInfo>& types);
  DecodeResult decode(const std::string& type_name, const std::uint8_t* data, std::size_t size) const;
  const TypeRegistry* registry(const std::string& type_name) const;

 private:
  std::map<std::string, TypeRegistry, std::less<>> registries_;
};

std::string guid_text(const Guid& guid);
// ISO-8601 UTC with nanoseconds: "2026-12-14T17:03:02.123456789Z".
std::string iso_time(std::int64_t ns);

// Topics, types, counts, time span and losses.
void write_info(LogFile& log, std::ostream& out);

struct ExportCounts {
  std::uint64_t samples = 0;
  std::uint64_t undecodable = 0;
};

// The topic's samples as YAML-like text, separated by "---" lines with the
// metadata as a comment. `limit` 0: all. Throws std::invalid_argument when
// the file has no such topic.
ExportCounts echo_topic(LogFile& log, const std::string& topic, std::ostream& out, std::uint64_t limit = 0);
// One header row (log_time_ns, source_time_ns, writer_guid, sequence_number,
// then the fields, see CsvLayout), one row per sample.
//
// The exports call `progress` (if set) as they go with the samples done of
// the total to do (fzm log export draws its progress line with it).
using ExportProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;
ExportCounts export_csv(LogFile& log, const std::string& topic, std::ostream& out,
                        const ExportProgress& progress = {});
// A JSON array, one object per line: {"log_time_ns", "source_time_ns",
// "writer_guid", "sequence_number", "data": {...}}.
ExportCounts export_json(LogFile& log, const std::string& topic, std::ostream& out,
                         const ExportProgress& progress = {});
// MCAP: one omgidl schema per type (the stored IDL), one cdr channel per
// topic with samples (metadata: qos, type), every selected sample with
// log_time = reception and publish_time = source timestamp.
ExportCounts export_mcap(LogFile& log, const std::vector<std::string>& include,
                         const std::vector<std::string>& exclude, std::ostream& out,
                         const ExportProgress& progress = {});

}  // namespace fzm::logger
