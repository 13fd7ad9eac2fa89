#pragma once
// The page fzm-foxglove serves at `/` over plain HTTP on its WebSocket port
// (docs/foxglove.md, "The page"): services/logger/foxglove/web/, compiled
// into the program so an installed binary serves it with no files beside it.

#include <string_view>
#include <vector>

namespace fzm::logger::foxglove {

struct WebFile {
  std::string_view path;          // the request path: "/", "/app.js", "/style.css"
  std::string_view content_type;  // with its charset
  std::string_view body;
};

// The page's files, in the order above.
const std::vector<WebFile>& web_files();

}  // namespace fzm::logger::foxglove
