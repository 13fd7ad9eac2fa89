# fzm_fuzzy_cli: `fzm fuzzy eval|show|plot`. fzm_cli_api is defined in
# services/cli (added later); CMake resolves the name at generate time.
fzm_library(fzm_fuzzy_cli
  SOURCES src/commands.cpp src/plot.cpp
  PUBLIC_LIBS fzm_fuzzy fzm_cli_api
  PRIVATE_LIBS PkgConfig::CAIRO)
