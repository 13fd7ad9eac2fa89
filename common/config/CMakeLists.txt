# fzm_config: what every loader of a project file shares (no DDS): the one
# error type (ConfigError, "file:line: field: problem"), the YAML reading
# primitives, and ParamTable, parameters declared once.
fzm_library(fzm_config INSTALL
  SOURCES src/error.cpp src/yaml.cpp src/params.cpp src/json.cpp
  PUBLIC_LIBS yaml-cpp)
