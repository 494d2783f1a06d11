#include "aerobat/apps/json_text.hpp"

namespace aerobat::apps {

std::string jsonText(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace aerobat::apps
