# fzm-logger: records every project topic as serialized CDR into SQLite;
# reads it back (info, echo, CSV/JSON/MCAP export) and replays it.
#   fzm_logger_core  no DDS: IDL parser, CDR codec, SQLite store, exporters
#   fzm_logger_dds   raw-CDR type support, recorder, replayer, live echo/topics
#   fzm_logger_plot  `fzm plot`: a recording drawn as the chapter's figures (no DDS)
#   fzm_logger_cli   the `fzm record|log|echo|topics|replay|plot` subcommands
fzm_library(fzm_logger_core INSTALL
  SOURCES src/core/idl.cpp src/core/cdr.cpp src/core/contracts.cpp src/core/format.cpp src/core/mcap.cpp src/core/readback.cpp
  PUBLIC_LIBS fzm_msgs SQLite::SQLite3 Threads::Threads)
target_sources(fzm_logger_core PRIVATE src/core/store.cpp src/core/select.cpp)

fzm_library(fzm_logger_dds INSTALL
  SOURCES src/dds/raw_type.cpp src/dds/endpoints.cpp src/dds/recorder.cpp src/dds/service.cpp
  PUBLIC_LIBS fzm_logger_core fzm_dds fzm_app)

fzm_executable(fzm-logger SOURCES main.cpp LIBS fzm_logger_dds)
# Load generator for the logger's tests and benchmark (not installed).
fzm_executable(fzm-logger-pub NOINSTALL SOURCES tools/pub.cpp LIBS fzm_app)
target_sources(fzm_logger_dds PRIVATE src/dds/live.cpp src/dds/replay.cpp)

# `fzm plot`: a recording drawn with the figures' code (no DDS).
fzm_library(fzm_logger_plot
  SOURCES src/plot/plot.cpp
  PUBLIC_LIBS fzm_logger_core fzm_figures_msg fzm_arm_figure)

# The `fzm` subcommands (wired into services/cli/main.cpp).
fzm_library(fzm_logger_cli
  SOURCES src/cli/commands.cpp
  PUBLIC_LIBS fzm_logger_dds fzm_logger_plot fzm_cli_api
  PRIVATE_LIBS fzm_sim_core)
