// fzm-bench-logger: recording throughput of fzm-logger against its two
// peers, measured in the same run: the DDS floor (fzm-bench-logger-bare-reader,
// a reader of the same topic, QoS and type support that only counts its
// samples, fed by the same publishers) and the raw insert rate of the same
// SQLite schema.
//
// For each payload size: spawns the bare reader and P fzm-logger-pub
// processes, then fzm-logger and P fzm-logger-pub processes
// (keep-all reliable writers on fzm/bench/ping), waits until every sample is
// acknowledged, stops the logger, checks the database holds every sample and
// no loss, and takes the logger's sustained rate from the first and last
// log time in the database. The peer inserts the same number of rows of the
// same size straight into a fresh database of the same schema, with the
// same batch size, on one thread. Prints a table with the ratio.
#include <sys/resource.h>
#include <unistd.h>
#include <csignal>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "fzm/dds/domain_lease.hpp"
#include "fzm/logger/progress.hpp"
#include "fzm/logger/store.hpp"
#include "fzm/process/child.hpp"

namespace {

namespace fs = std::filesystem;
using namespace fzm::logger;

// A PingSample with `payload` octets serializes to 4 + 8 + 8 + 4 + payload bytes.
constexpr std::size_t kPingOverhead = 24;

struct RawRun {
  double rate = 0;    // rows/s, wall clock
  double cpu_us = 0;  // CPU time per row
};

double thread_cpu_seconds() {
  timespec t{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

RawRun raw_insert_rate(const fs::path& path, std::uint64_t rows, std::size_t size, std::size_t batch) {
  fs::remove(path);
  Database db(path.string(), Database::Mode::kCreate);
  create_schema(db);
  TopicInfo t;
  t.name = "fzm/bench/ping";
  t.type_name = "fzm::msg::PingSample";
  t.idl_file = "system";
  t.qos = "reliable, volatile, keep-all";
  write_catalogue(db, {t}, {{t.type_name, "system", "module fzm { module msg { }; };"}},
                  {{"format", "fzm-logger"}});
  db.exec("INSERT INTO writers(id, guid, topic_id) VALUES(1, x'00000000000000000000000000000001', 1)");
  Statement insert(
      db,
      "INSERT INTO samples(topic_id, log_time_ns, source_time_ns, writer_id, sequence_number, data) "
      "VALUES(?,?,?,?,?,?)");
  std::vector<std::uint8_t> data(size, 0x5a);
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_seconds();
  for (std::uint64_t i = 0; i < rows;) {
    db.exec("BEGIN");
    for (std::size_t k = 0; k < batch && i < rows; ++k, ++i) {
      const auto now = now_ns();
      insert.bind(1, 1)
          .bind(2, now)
          .bind(3, now)
          .bind(4, 1)
          .bind(5, static_cast<std::int64_t>(i + 1))
          .bind_blob(6, data.data(), data.size())
          .run();
    }
    db.exec("COMMIT");
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return {static_cast<double>(rows) / secs,
          (thread_cpu_seconds() - cpu_start) * 1e6 / static_cast<double>(rows)};
}

// CPU seconds (user + system) a live process has used, from /proc.
double process_cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(in, line);
  const auto close = line.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(line.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// CPU seconds used by this process's reaped children so far.
double children_cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_CHILDREN, &u);
  auto secs = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
  };
  return secs(u.ru_utime) + secs(u.ru_stime);
}

struct LoggerRun {
  double rate = 0;
  double seconds = 0;
  double logger_cpu_s = 0;
  double publishers_cpu_s = 0;
  std::uint64_t stored = 0;
  std::uint64_t lost = 0;
  bool ok = false;
};

struct BareRun {
  double rate = 0;
  double cpu_s = 0;
  std::uint64_t received = 0;
  bool ok = false;
};

std::vector<fzm::process::Child> spawn_publishers(const std::string& bin,
                                                  const std::map<std::string, std::string>& env,
                                                  std::uint64_t per, int publishers, std::size_t payload,
                                                  const std::vector<std::string>& pub_args) {
  std::vector<fzm::process::Child> pubs;
  for (int p = 0; p < publishers; ++p) {
    std::vector<std::string> argv{bin + "/fzm-logger-pub",
                                  "--count",
                                  std::to_string(per),
                                  "--payload",
                                  std::to_string(payload),
                                  "--wait",
                                  "120",
                                  "--log-level",
                                  "warn"};
    argv.insert(argv.end(), pub_args.begin(), pub_args.end());
    pubs.push_back(fzm::process::Child::spawn({argv, env, "", fzm::process::Output::kDiscard, ""}));
  }
  return pubs;
}

// The floor: the same publishers into a reader that only counts.
BareRun bare_rate(const std::string& bin, int domain, const fs::path& dir, std::uint64_t total,
                  int publishers, std::size_t payload, int ack_delay_ms,
                  const std::vector<std::string>& pub_args) {
  using fzm::process::Child;
  const fs::path out = dir / ("fzm-bench-logger-bare-" + std::to_string(::getpid()) + ".out");
  fs::remove(out);
  const std::map<std::string, std::string> env{{"FZM_DOMAIN", std::to_string(domain)}};
  auto reader = Child::spawn({{bin + "/fzm-bench-logger-bare-reader", "--log-level", "warn", "--ack-delay-ms",
                               std::to_string(ack_delay_ms)},
                              env,
                              "",
                              fzm::process::Output::kFile,
                              out.string()});
  const auto per = total / static_cast<std::uint64_t>(publishers);
  auto pubs = spawn_publishers(bin, env, per, publishers, payload, pub_args);
  BareRun run;
  run.ok = true;
  for (auto& p : pubs) {
    const auto s = p.wait_for(std::chrono::minutes(10));
    if (!s || !s->success()) run.ok = false;
  }
  run.cpu_s = process_cpu_seconds(reader.pid());
  if (!reader.terminate(std::chrono::seconds(30)).success()) run.ok = false;
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(out);
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(R"(received (\d+) first_ns (\d+) last_ns (\d+) lost (\d+))"))) {
    run.ok = false;
    return run;
  }
  run.received = std::stoull(m[1].str());
  const double seconds = static_cast<double>(std::stoll(m[3].str()) - std::stoll(m[2].str())) * 1e-9;
  run.rate = seconds > 0 ? static_cast<double>(run.received - 1) / seconds : 0;
  run.ok = run.ok && run.received == per * static_cast<std::uint64_t>(publishers) && m[4].str() == "0";
  return run;
}

LoggerRun logger_rate(const std::string& bin, int domain, const fs::path& path, std::uint64_t total,
                      int publishers, std::size_t payload, int batch, int ack_delay_ms,
                      const std::vector<std::string>& pub_args) {
  using fzm::process::Child;
  fs::remove(path);
  const std::map<std::string, std::string> env{{"FZM_DOMAIN", std::to_string(domain)}};
  auto logger = Child::spawn(
      {{bin + "/fzm-logger", "-o", path.string(), "--include", "fzm/bench/ping", "--batch-samples",
        std::to_string(batch), "--ack-delay-ms", std::to_string(ack_delay_ms), "--log-level", "warn"},
       env,
       "",
       fzm::process::Output::kDiscard,
       ""});
  const auto per = total / static_cast<std::uint64_t>(publishers);
  auto pubs = spawn_publishers(bin, env, per, publishers, payload, pub_args);
  LoggerRun run;
  run.ok = true;
  const double children_before = children_cpu_seconds();
  for (auto& p : pubs) {
    const auto s = p.wait_for(std::chrono::minutes(10));
    if (!s || !s->success()) run.ok = false;
  }
  run.publishers_cpu_s = children_cpu_seconds() - children_before;
  run.logger_cpu_s = process_cpu_seconds(logger.pid());
  if (!logger.terminate(std::chrono::seconds(30)).success()) run.ok = false;
  LogFile log(path.string());
  const auto* t = log.find_topic("fzm/bench/ping");
  if (t == nullptr || !t->first_ns || !t->last_ns) return run;
  run.stored = t->samples;
  run.lost = t->lost;
  run.seconds = static_cast<double>(*t->last_ns - *t->first_ns) * 1e-9;
  run.rate = run.seconds > 0 ? static_cast<double>(run.stored - 1) / run.seconds : 0;
  run.ok = run.ok && run.stored == per * static_cast<std::uint64_t>(publishers) && run.lost == 0;
  return run;
}

// What a SIGKILL of the logger at saturation costs, split by where each
// sample was: written by the publishers; taken from DDS by the logger (its
// --progress-file); committed (the database). The publishers are frozen
// (SIGSTOP) before the kill, so "written" is what they had written when the
// logger died; afterwards they are resumed and stopped, and say how far they
// got. written - taken: never reached the logger (in a writer's history, in
// transit, or in the logger's DDS reader caches); taken - committed: the
// logger's own loss, the one docs/logger.md bounds.
struct KillRun {
  std::uint64_t written = 0, taken = 0, committed = 0, stored = 0;
  double seconds = 0;
  bool ok = false;
};

KillRun kill_run(const std::string& bin, int domain, const fs::path& dir, int publishers, std::size_t payload,
                 int batch, double after_s, const std::vector<std::string>& pub_args) {
  using fzm::process::Child;
  const fs::path db = dir / "fzm-bench-logger-kill.db";
  const fs::path progress = dir / "fzm-bench-logger-kill.progress";
  fs::remove(db);
  fs::remove(progress);
  const std::map<std::string, std::string> env{{"FZM_DOMAIN", std::to_string(domain)}};
  auto logger =
      Child::spawn({{bin + "/fzm-logger", "-o", db.string(), "--include", "fzm/bench/ping", "--batch-samples",
                     std::to_string(batch), "--progress-file", progress.string(), "--log-level", "warn"},
                    env,
                    "",
                    fzm::process::Output::kDiscard,
                    ""});
  std::vector<Child> pubs;
  std::vector<fs::path> outs;
  for (int p = 0; p < publishers; ++p) {
    outs.push_back(dir / ("fzm-bench-logger-pub" + std::to_string(p) + ".out"));
    fs::remove(outs.back());
    std::vector<std::string> argv{bin + "/fzm-logger-pub",
                                  "--count",
                                  "1000000000",
                                  "--payload",
                                  std::to_string(payload),
                                  "--wait",
                                  "30",
                                  "--log-level",
                                  "warn"};
    argv.insert(argv.end(), pub_args.begin(), pub_args.end());
    pubs.push_back(Child::spawn({argv, env, "", fzm::process::Output::kFile, outs.back().string()}));
  }
  KillRun run;
  // Saturation first: wait until the logger commits, then let it run.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < give_up) {
    const auto p = fzm::logger::read_progress(progress.string());
    if (p && p->committed > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto start = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(after_s));
  for (auto& p : pubs) p.signal_group(SIGSTOP);
  logger.signal_group(SIGKILL);
  const auto killed = logger.wait_for(std::chrono::seconds(10));
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (auto& p : pubs) {
    p.signal_group(SIGCONT);
    p.signal_group(SIGTERM);
  }
  run.ok = killed.has_value();
  for (auto& p : pubs) {
    const auto s = p.wait_for(std::chrono::seconds(30));
    if (!s || !s->success()) run.ok = false;
  }
  for (const auto& out : outs) {
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::smatch m;
    if (std::regex_search(text, m, std::regex(R"(written (\d+) samples)")))
      run.written += std::stoull(m[1].str());
    else
      run.ok = false;
    fs::remove(out);
  }
  if (const auto p = fzm::logger::read_progress(progress.string())) {
    run.taken = p->taken;
    run.committed = p->committed;
  } else {
    run.ok = false;
  }
  LogFile log(db.string());
  if (const auto* t = log.find_topic("fzm/bench/ping")) run.stored = t->samples;
  // The progress file's committed count is set just after each COMMIT: a
  // kill between the two leaves it one batch behind the database.
  run.ok = run.ok && run.committed <= run.stored && run.stored <= run.taken && run.taken <= run.written;
  fs::remove(db);
  fs::remove(fs::path(db.string() + "-wal"));
  fs::remove(fs::path(db.string() + "-shm"));
  fs::remove(progress);
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Logger throughput vs the raw SQLite insert rate of the same schema", "fzm-bench-logger"};
  std::uint64_t samples = 1'000'000;
  int publishers = 4;
  std::vector<std::size_t> sizes{64, 1024};
  int batch = 10000;
  int domain = -1;
  std::string bin = fs::path(argv[0]).parent_path().string();
  std::string dir = fs::temp_directory_path().string();
  std::vector<std::string> pub_args;
  app.add_option("--pub-args", pub_args, "extra arguments for each fzm-logger-pub")->allow_extra_args(false);
  app.add_option("--samples", samples, "samples per size (all publishers together)")->capture_default_str();
  app.add_option("--publishers", publishers, "publisher processes")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_option("--sizes", sizes, "serialized sample sizes in bytes (>= 24)")->capture_default_str();
  app.add_option("--batch", batch, "samples per transaction (logger and peer)")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id (default: a free one, leased as the tests do)");
  app.add_option("--bin", bin, "directory holding fzm-logger and fzm-logger-pub")->capture_default_str();
  app.add_option("--dir", dir, "where to put the databases")->capture_default_str();
  double kill_after = 0;
  int kill_runs = 3;
  app.add_option("--kill-after", kill_after,
                 "instead of the throughput table: SIGKILL the logger this many seconds into a saturating "
                 "recording and split what it cost (written / taken / committed), --kill-runs times")
      ->check(CLI::PositiveNumber);
  app.add_option("--kill-runs", kill_runs, "runs of --kill-after per size")->check(CLI::Range(1, 100));
  std::vector<int> ack_delays{20};  // fzm-logger's --ack-delay-ms default (RawReader::kDrainAckDelay)
  app.add_option(
         "--ack-delays", ack_delays,
         "the readers' --ack-delay-ms (logger and bare reader): a row per value, alternated per size, "
         "so a change is measured beside the default in one run")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  CLI11_PARSE(app, argc, argv);
  std::optional<fzm::dds::DomainLease> lease;
  if (domain < 0) domain = lease.emplace().id();
  if (kill_after > 0) {
    std::printf(
        "| sample size | publishers | run | written | taken by the logger | committed (database) | never "
        "reached the logger | taken, not committed (the logger's loss) | bound: queue + batch |\n"
        "|---|---|---|---|---|---|---|---|---|\n");
    bool all_ok = true;
    for (const auto size : sizes) {
      for (int r = 1; r <= kill_runs; ++r) {
        const auto k =
            kill_run(bin, domain, dir, publishers, size - kPingOverhead, batch, kill_after, pub_args);
        const std::uint64_t bound = 2 * static_cast<std::uint64_t>(batch);
        const std::uint64_t lost = k.taken - k.stored;
        std::printf("| %zu B | %d | %d | %llu | %llu | %llu | %llu | %llu | %llu |%s\n", size, publishers, r,
                    static_cast<unsigned long long>(k.written), static_cast<unsigned long long>(k.taken),
                    static_cast<unsigned long long>(k.stored),
                    static_cast<unsigned long long>(k.written - k.taken),
                    static_cast<unsigned long long>(lost), static_cast<unsigned long long>(bound),
                    !k.ok ? " INCOMPLETE" : (lost > bound ? " OVER THE BOUND" : ""));
        std::fflush(stdout);
        all_ok = all_ok && k.ok && lost <= bound;
      }
    }
    return all_ok ? 0 : 1;
  }
  std::printf(
      "| sample size | samples | publishers | ack delay (ms) | bare reader (samples/s) | logger (samples/s) "
      "| logger / bare | "
      "over (s) | raw SQLite (rows/s) | logger / raw | stored | lost | bare CPU µs/sample | logger CPU "
      "µs/sample | raw CPU µs/row | publishers CPU µs/sample |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  bool all_ok = true;
  for (const auto size : sizes) {
    if (size < kPingOverhead) {
      std::fprintf(stderr, "size %zu < %zu\n", size, kPingOverhead);
      return 2;
    }
    for (const int ack : ack_delays) {
      const auto bare =
          bare_rate(bin, domain, fs::path(dir), samples, publishers, size - kPingOverhead, ack, pub_args);
      const auto logger = logger_rate(bin, domain, fs::path(dir) / "fzm-bench-logger.db", samples, publishers,
                                      size - kPingOverhead, batch, ack, pub_args);
      const auto raw =
          raw_insert_rate(fs::path(dir) / "fzm-bench-raw.db", samples, size, static_cast<std::size_t>(batch));
      const double n = static_cast<double>(samples);
      std::printf(
          "| %zu B | %llu | %d | %d | %.0f | %.0f | %.2f | %.2f | %.0f | %.2f | %llu | %llu | %.2f | %.2f | "
          "%.2f | %.2f |%s%s\n",
          size, static_cast<unsigned long long>(samples), publishers, ack, bare.rate, logger.rate,
          bare.rate > 0 ? logger.rate / bare.rate : 0, logger.seconds, raw.rate, logger.rate / raw.rate,
          static_cast<unsigned long long>(logger.stored), static_cast<unsigned long long>(logger.lost),
          bare.cpu_s * 1e6 / n, logger.logger_cpu_s * 1e6 / n, raw.cpu_us, logger.publishers_cpu_s * 1e6 / n,
          logger.ok ? "" : " INCOMPLETE", bare.ok ? "" : " BARE-INCOMPLETE");
      std::fflush(stdout);
      all_ok = all_ok && logger.ok && bare.ok;
      fs::remove(fs::path(dir) / "fzm-bench-logger.db");
      fs::remove(fs::path(dir) / "fzm-bench-raw.db");
    }
  }
  return all_ok ? 0 : 1;
}
