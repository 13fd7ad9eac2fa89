# fzm-logger: records every project topic as serialized CDR into SQLite;
# reads it back (info, echo, CSV/JSON/MCAP export) and replays it.
#   fzm_logger_core  no DDS: IDL parser, CDR codec, SQLite store, exporters
#   fzm_logger_dds   raw-CDR type support, recorder, replayer, live echo/topics
#   fzm_logger_cli   the `fzm record|log|echo|topics|replay` subcommands
fzm_library(fzm_logger_core INSTALL
  SOURCES src/core/idl.cpp src/core/cdr.cpp src/core/contracts.cpp
  PUBLIC_LIBS fzm_msgs SQLite::SQLite3 Threads::Threads)
