#include <set>

#include "core/scene/CaseDescription.hpp"
#include "core/scene/CaseJsonReader.hpp"

namespace liqdem {

namespace {
// One open object or array while parsing, to name where a repeated key sits.
struct OpenContainer {
  bool array = false;
  std::size_t next_index = 0;
  std::set<std::string> keys;
  std::string last_key;
  std::string pointer;
};
}  // namespace

nlohmann::json read_case_text(std::string_view text) {
  using nlohmann::json;
  std::vector<OpenContainer> open;
  std::vector<CaseError> duplicates;
  auto child = [&]() {
    if (open.empty()) return std::string();
    OpenContainer& top = open.back();
    return top.array ? case_json::child_pointer(top.pointer, top.next_index++)
                     : case_json::child_pointer(top.pointer, top.last_key);
  };
  const json::parser_callback_t track = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start: {
        OpenContainer c;
        c.array = event == json::parse_event_t::array_start;
        c.pointer = child();
        open.push_back(std::move(c));
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        open.pop_back();
        break;
      case json::parse_event_t::key: {
        OpenContainer& top = open.back();
        top.last_key = parsed.get<std::string>();
        if (!top.keys.insert(top.last_key).second)
          duplicates.push_back({case_json::child_pointer(top.pointer, top.last_key),
                                "key \"" + top.last_key + "\" appears twice in this object"});
        break;
      }
      case json::parse_event_t::value:
        if (!open.empty() && open.back().array) ++open.back().next_index;
        break;
    }
    return true;
  };
  json parsed;
  try {
    parsed = json::parse(text.begin(), text.end(), track);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    // Drop nlohmann's "[json.exception.parse_error.101] " prefix.
    if (const auto close = what.find("] "); close != std::string::npos) what.erase(0, close + 2);
    throw CaseInvalid({{"", "not valid JSON: " + what}});
  }
  if (!duplicates.empty()) throw CaseInvalid(std::move(duplicates));
  return parsed;
}

}  // namespace liqdem
