# fzm-bench-logger: process-level recording throughput vs raw SQLite inserts.
fzm_executable(fzm-bench-logger NOINSTALL SOURCES bench_logger.cpp LIBS fzm_logger_core fzm_process CLI11::CLI11)
add_dependencies(fzm-bench-logger fzm-logger fzm-logger-pub)
