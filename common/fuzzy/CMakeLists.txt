# fzm_fuzzy: the fuzzy inference engine of the chapter (terms, Mamdani and
# Sugeno inference, fuzzylite's FLL language, YAML). No DDS, no fuzzylite;
# Function terms are parsed by muparser (libmuparser-dev).
fzm_library(fzm_fuzzy INSTALL
  SOURCES src/term.cpp src/model.cpp src/controller.cpp src/compile.cpp src/evaluate.cpp src/general.cpp
          src/yaml_io.cpp src/fll_io.cpp
  PRIVATE_LIBS yaml-cpp PkgConfig::MUPARSER)
# LoadError is one of the project's config::ConfigError.
target_link_libraries(fzm_fuzzy PUBLIC fzm_config)

# fzm_fuzzy_cli: `fzm fuzzy eval|show|plot`, linked into services/cli.
add_subdirectory(cli)
