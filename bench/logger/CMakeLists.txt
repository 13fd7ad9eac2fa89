# fzm-bench-logger: process-level recording throughput vs raw SQLite inserts.
fzm_executable(fzm-bench-logger NOINSTALL SOURCES bench_logger.cpp LIBS fzm_logger_core fzm_process CLI11::CLI11)
# The floor it is measured against: a reader that only counts (same topic, QoS, type support).
fzm_executable(fzm-bench-logger-bare-reader NOINSTALL SOURCES bare_reader.cpp LIBS fzm_logger_dds)
add_dependencies(fzm-bench-logger fzm-logger fzm-logger-pub fzm-bench-logger-bare-reader)
