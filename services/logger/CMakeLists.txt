# fzm-logger: records every project topic as serialized CDR into SQLite;
# reads it back (info, echo, CSV/JSON/MCAP export) and replays it.
#   core/  fzm_logger_core  no DDS: IDL parser, CDR codec, SQLite store, exporters
#   dds/   fzm_logger_dds   raw-CDR type support, recorder, replayer, live echo/topics
#   plot/  fzm_logger_plot  `fzm plot`: a recording drawn as the chapter's figures
#                           (the generated types decode samples; no DDS entities)
#   cli/   fzm_logger_cli   the `fzm record|log|echo|topics|replay|plot|foxglove` subcommands
#   foxglove/               fzm-foxglove: every topic live in Foxglove (foxglove/CMakeLists.txt)
fzm_library(fzm_logger_core INSTALL
  SOURCES core/src/idl.cpp core/src/cdr.cpp core/src/contracts.cpp core/src/format.cpp core/src/mcap.cpp
          core/src/readback.cpp core/src/sqlite.cpp core/src/schema.cpp core/src/store_writer.cpp
          core/src/log_file.cpp core/src/select.cpp core/src/lockstep_replay.cpp core/src/progress.cpp
  INCLUDE_DIRS core/include
  PUBLIC_LIBS SQLite::SQLite3 Threads::Threads fzm_contract fzm_config
  PRIVATE_LIBS fzm_idl_sources)

fzm_library(fzm_logger_dds INSTALL
  SOURCES dds/src/raw_type.cpp dds/src/endpoints.cpp dds/src/recorder.cpp dds/src/service.cpp
          dds/src/live.cpp dds/src/replay.cpp dds/src/lockstep_replay.cpp
  INCLUDE_DIRS dds/include
  PUBLIC_LIBS fzm_logger_core fzm_dds fzm_app)

fzm_executable(fzm-logger SOURCES main.cpp LIBS fzm_logger_dds)
# Load generator for the logger's tests and benchmark (not installed).
fzm_executable(fzm-logger-pub NOINSTALL SOURCES tools/pub.cpp LIBS fzm_app)

# `fzm plot`: a recording drawn with the figures' code.
fzm_library(fzm_logger_plot
  SOURCES plot/src/plot.cpp
  INCLUDE_DIRS plot/include
  PUBLIC_LIBS fzm_logger_core fzm_contract fzm_msgs fzm_figures_msg)

# fzm-foxglove, the Foxglove WebSocket bridge (and `fzm foxglove`).
add_subdirectory(foxglove)

# The `fzm` subcommands (wired into services/cli/main.cpp).
fzm_library(fzm_logger_cli
  SOURCES cli/src/commands.cpp
  INCLUDE_DIRS cli/include
  PUBLIC_LIBS fzm_logger_dds fzm_logger_plot fzm_foxglove_dds fzm_cli_api)
