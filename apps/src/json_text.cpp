#include "aerobat/apps/json_text.hpp"

namespace aerobat::apps {

std::string jsonText(const Json& j, int indent) {
  return j.dump(indent, ' ', false, Json::error_handler_t::replace);
}

}  // namespace aerobat::apps
