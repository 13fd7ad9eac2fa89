#pragma once
// The former name of config::ConfigError; kept so code written against it
// still builds. New code includes fzm/config/error.hpp.
#include "fzm/config/error.hpp"

namespace fzm::config {
using FileError [[deprecated("use fzm::config::ConfigError")]] = ConfigError;
}  // namespace fzm::config
