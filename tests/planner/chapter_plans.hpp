#pragma once
// The chapter's four plans of §5.3, its subscripts written out, and the
// comparison word for word (hyphens and punctuation are not words): shared
// by the plan's unit tests and the system tests that read the plan the
// running fzm-planner published.
#include <cctype>
#include <string>
#include <string_view>
#include <vector>

namespace fzm::planner::chapter_text {

inline constexpr const char* kChapterExperiment1 =
    "first follow corridor C1 up to junction J1, then traverse junction J1, then follow corridor C2 up to "
    "door "
    "D4, get-close-to door D4, then cross it, then traverse room R2, and finally get-close-to the desk.";
inline constexpr const char* kChapterExperiment2 =
    "first traverse room R1 up to door D1, get-close-to door D1, then cross it, then reverse junction J1, "
    "then "
    "follow corridor C1 and finally get-close-to goal position.";
inline constexpr const char* kChapterExperiments3And4 =
    "first traverse room R1 up to door D1, get-close-to door D1, then cross it, then traverse corridor C2 up "
    "to "
    "door D7, then get-close-to door D7, then cross it, then traverse room R4, and finally get-close-to the "
    "bookcase.";

// The lower-case words of `text`.
inline std::vector<std::string> words(std::string_view text) {
  std::vector<std::string> out;
  std::string w;
  for (const char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)) != 0) {
      w += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!w.empty()) {
      out.push_back(w);
      w.clear();
    }
  }
  if (!w.empty()) out.push_back(w);
  return out;
}

}  // namespace fzm::planner::chapter_text
