# fzm_config: what every loader of a project file shares (no DDS, no YAML):
# the error that names the file, the line and the field.
fzm_library(fzm_config INSTALL SOURCES src/file_error.cpp)
