#include "aerobat/core/config.hpp"

#include <sstream>

namespace aerobat::core {

std::string joinWords(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

ConfigNode ConfigNode::loadFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ConfigError(path.string() + ": file not found");
  }
  auto ctx = std::make_shared<Context>();
  ctx->file = path.string();
  ctx->dir = std::filesystem::absolute(path).parent_path();
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << path.string() << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": malformed YAML: " << e.msg;
    throw ConfigError(os.str());
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(path.string() + ": expected a YAML mapping at the top level");
  return ConfigNode(root, ctx, "");
}

ConfigNode ConfigNode::parse(const std::string& text, const std::string& origin) {
  auto ctx = std::make_shared<Context>();
  ctx->file = origin;
  ctx->dir = std::filesystem::current_path();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << origin << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": malformed YAML: " << e.msg;
    throw ConfigError(os.str());
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError(origin + ": expected a YAML mapping at the top level");
  return ConfigNode(root, ctx, "");
}

void ConfigNode::applyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + assignment + "': expected key=value (e.g. planner.rate_hz=10)");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  // An empty value parses as YAML null, which would silently restore the built-in default.
  if (text.find_first_not_of(" \t") == std::string::npos) {
    throw ConfigError("--set '" + assignment + "': empty value for " + key +
                      " (expected key=value with a non-empty value)");
  }
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + key + ": value '" + text + "' is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::string part;
  std::istringstream is(key);
  while (std::getline(is, part, '.')) {
    if (part.empty()) throw ConfigError("--set '" + assignment + "': empty component in key '" + key + "'");
    parts.push_back(part);
  }
  // Walk with explicit node copies: yaml-cpp nodes are handles, assignment rebinds them.
  std::vector<YAML::Node> chain{node_};
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (walked.empty() ? "" : ".") + parts[i];
    YAML::Node next = chain.back()[parts[i]];
    if (next.IsDefined() && !next.IsNull() && !next.IsMap()) {
      throw ConfigError("--set " + key + ": '" + walked + "' is a value, not a group of keys");
    }
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
      ctx_->set_by.emplace(dotted(walked), dotted(key));  // a group only this override made
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
  ctx_->overridden.insert(dotted(key));
  ctx_->set_by[dotted(key)] = dotted(key);
}

bool ConfigNode::has(const std::string& key) const {
  if (!node_.IsDefined() || !node_.IsMap()) return false;
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

ConfigNode ConfigNode::child(const std::string& key) const {
  markUsed(key);
  if (!has(key)) return ConfigNode(YAML::Node(YAML::NodeType::Map), ctx_, dotted(key));
  const YAML::Node n = node_[key];
  if (!n.IsMap()) fail(key, "expected a group of keys, got '" + valueText(key) + "'");
  return ConfigNode(n, ctx_, dotted(key));
}

double ConfigNode::getNumber(const std::string& key, double fallback, double lo, double hi) const {
  const double v = get<double>(key, fallback);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream os;
    os << "value " << v << " is out of range (allowed: " << lo << " to " << hi << ")";
    fail(key, os.str());
  }
  return v;
}

long ConfigNode::getInt(const std::string& key, long fallback, long lo, long hi) const {
  const long v = get<long>(key, fallback);
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << "value " << v << " is out of range (allowed: " << lo << " to " << hi << ")";
    fail(key, os.str());
  }
  return v;
}

std::string ConfigNode::getEnum(const std::string& key, const std::string& fallback,
                                const std::vector<std::string>& allowed) const {
  const std::string v = get<std::string>(key, fallback);
  for (const auto& a : allowed) {
    if (a == v) return v;
  }
  fail(key, "'" + v + "' is not allowed (allowed: " + joinWords(allowed) + ")");
}

std::vector<double> ConfigNode::getNumbers(const std::string& key, const std::vector<double>& fallback,
                                           int n) const {
  const auto v = get<std::vector<double>>(key, fallback);
  if (n >= 0 && static_cast<int>(v.size()) != n) {
    fail(key, "expected a list of " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
  }
  return v;
}

Eigen::Vector3d ConfigNode::getVec3(const std::string& key, const Eigen::Vector3d& fallback) const {
  const auto v = getNumbers(key, {fallback.x(), fallback.y(), fallback.z()}, 3);
  return {v[0], v[1], v[2]};
}

std::filesystem::path ConfigNode::getPath(const std::string& key, const std::string& fallback) const {
  const std::string text = get<std::string>(key, fallback);
  std::filesystem::path p(text);
  if (p.empty() || p.is_absolute()) return p;
  if (ctx_->overridden.count(dotted(key)) != 0) return std::filesystem::absolute(p);
  return (ctx_->dir / p).lexically_normal();
}

void ConfigNode::rejectUnknownKeys() const { rejectUnknownIn(node_, prefix_); }

std::string ConfigNode::keyNameAt(const YAML::Node& key, const std::string& map_path) const {
  if (key.IsScalar()) return key.Scalar();
  if (key.IsNull()) return "null";
  const std::string problem = (map_path.empty() ? "" : map_path + ": ") + (key.IsSequence() ? "a list" : "a map") +
                              " is used as a key (a key must be a name)";
  const auto by = ctx_->set_by.find(map_path);
  if (by != ctx_->set_by.end()) throw ConfigError("--set " + by->second + ": " + problem);
  throw ConfigError(ctx_->file + ":" + std::to_string(key.Mark().line + 1) + ": " + problem);
}

void ConfigNode::rejectUnknownIn(const YAML::Node& node, const std::string& prefix) const {
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    const std::string name = keyNameAt(kv.first, prefix);
    const std::string path = prefix.empty() ? name : prefix + "." + name;
    if (ctx_->used.count(path) == 0) {
      std::vector<std::string> siblings;
      const std::string parent = prefix.empty() ? "" : prefix + ".";
      for (const auto& u : ctx_->used) {
        if (u.rfind(parent, 0) == 0 && u.find('.', parent.size()) == std::string::npos) {
          siblings.push_back(u.substr(parent.size()));
        }
      }
      // A key an override made is that override's fault: name its whole dotted key.
      const auto by = ctx_->set_by.find(path);
      std::string msg = by == ctx_->set_by.end() ? ctx_->file + ": " + path + ": unknown key"
                        : by->second == path     ? "--set " + path + ": unknown key"
                                                 : "--set " + by->second + ": unknown key '" + path + "'";
      if (!siblings.empty()) msg += " (allowed here: " + joinWords(siblings) + ")";
      throw ConfigError(msg);
    }
    rejectUnknownIn(kv.second, path);
  }
}

void ConfigNode::fail(const std::string& key, const std::string& problem) const {
  const std::string path = dotted(key);
  if (ctx_->overridden.count(path) != 0) throw ConfigError("--set " + path + ": " + problem);
  throw ConfigError(ctx_->file + ": " + path + ": " + problem);
}

const std::string& ConfigNode::file() const noexcept { return ctx_->file; }

std::string ConfigNode::dotted(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

void ConfigNode::markUsed(const std::string& key) const { ctx_->used.insert(dotted(key)); }

std::string ConfigNode::valueText(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

}  // namespace aerobat::core
