#pragma once
/// \file config.hpp
/// YAML configuration: options structs are filled from a ConfigNode, which remembers the file
/// and dotted key of every value so that errors read
///   `config/missions/hallway.yaml: planner.horizon: 'frontr' is not allowed (allowed: time, ...)`
/// and which records every key read so that keys nobody read (typos, stale keys, unknown
/// `--set` overrides) are rejected by rejectUnknownKeys() before anything starts.

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "aerobat/core/enum_names.hpp"

namespace aerobat::core {

/// A configuration or input error a user can act on; thrown before a run starts.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One node of a loaded YAML document.
class ConfigNode {
 public:
  /// Load a YAML file. Throws ConfigError naming the file for a missing file or bad YAML.
  static ConfigNode loadFile(const std::filesystem::path& path);
  /// Parse YAML text (tests, built-in defaults); `origin` stands in for the file name.
  static ConfigNode parse(const std::string& text, const std::string& origin);

  /// Apply `key.sub=value` (value parsed as YAML, so `[30,12,1.5]` is a list). Creates the
  /// path when absent; rejectUnknownKeys() later rejects keys that no options struct reads,
  /// naming the whole key of the override. An empty value is an error (it would read as null:
  /// the built-in default).
  void applyOverride(const std::string& assignment);

  [[nodiscard]] bool has(const std::string& key) const;
  /// Child map; an absent child yields an empty node whose getters return their defaults.
  [[nodiscard]] ConfigNode child(const std::string& key) const;

  template <typename T>
  [[nodiscard]] T get(const std::string& key, const T& fallback) const {
    return has(key) ? convert<T>(key) : (markUsed(key), fallback);
  }
  template <typename T>
  [[nodiscard]] T require(const std::string& key) const {
    if (!has(key)) fail(key, "missing required key");
    return convert<T>(key);
  }
  /// A number checked against [lo, hi].
  [[nodiscard]] double getNumber(const std::string& key, double fallback, double lo, double hi) const;
  /// An integer checked against [lo, hi].
  [[nodiscard]] long getInt(const std::string& key, long fallback, long lo, long hi) const;
  /// A string that must be one of `allowed`.
  [[nodiscard]] std::string getEnum(const std::string& key, const std::string& fallback,
                                    const std::vector<std::string>& allowed) const;
  /// An enum spelled as one of `table`'s names (core/enum_names.hpp); the error lists them.
  template <typename E, std::size_t N>
  [[nodiscard]] E getEnum(const std::string& key, E fallback, const std::array<EnumName<E>, N>& table) const {
    const std::string text = getEnum(key, std::string(enumName(table, fallback)), enumNames(table));
    return *parseEnum(table, text);
  }
  /// A list of exactly `n` numbers (n < 0: any length).
  [[nodiscard]] std::vector<double> getNumbers(const std::string& key, const std::vector<double>& fallback,
                                               int n) const;
  [[nodiscard]] Eigen::Vector3d getVec3(const std::string& key, const Eigen::Vector3d& fallback) const;
  /// A path, resolved relative to the directory of the file it was written in (or to the
  /// current directory when it came from an override).
  [[nodiscard]] std::filesystem::path getPath(const std::string& key, const std::string& fallback) const;

  /// The name of `key`, a key of this node's map as iterated from yaml(). Throws ConfigError
  /// naming the file (and line) when it is a list or a map (YAML allows `? [1, 2]: x`, or
  /// `{position, [4, 2]}`, which makes `[4, 2]` a key): a key must be a name. A null key reads
  /// as "null", which no options struct knows.
  [[nodiscard]] std::string keyName(const YAML::Node& key) const { return keyNameAt(key, prefix_); }

  /// Throw ConfigError for the first key in this subtree that no getter asked for.
  void rejectUnknownKeys() const;

  /// Throw ConfigError naming this node's file and `key`.
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;

  [[nodiscard]] const std::string& file() const noexcept;
  /// Full dotted path of `key` below this node.
  [[nodiscard]] std::string dotted(const std::string& key) const;
  [[nodiscard]] const YAML::Node& yaml() const noexcept { return node_; }

 private:
  struct Context {
    std::string file;
    std::filesystem::path dir;
    std::set<std::string> used;        // dotted keys read by a getter
    std::set<std::string> overridden;  // dotted keys set by applyOverride
    /// Dotted keys an override created (its key, and groups that did not exist before it)
    /// -> that override's whole key, for unknown-key errors.
    std::map<std::string, std::string> set_by;
  };
  ConfigNode(YAML::Node node, std::shared_ptr<Context> ctx, std::string prefix)
      : node_(std::move(node)), ctx_(std::move(ctx)), prefix_(std::move(prefix)) {}

  void markUsed(const std::string& key) const;
  [[nodiscard]] std::string valueText(const std::string& key) const;
  void rejectUnknownIn(const YAML::Node& node, const std::string& prefix) const;
  [[nodiscard]] std::string keyNameAt(const YAML::Node& key, const std::string& map_path) const;

  template <typename T>
  T convert(const std::string& key) const {
    markUsed(key);
    try {
      return node_[key].template as<T>();
    } catch (const YAML::Exception&) {
      fail(key, "'" + valueText(key) + "' is not " + typeName<T>());
    }
  }
  template <typename T>
  static std::string typeName();

  YAML::Node node_;
  std::shared_ptr<Context> ctx_;
  std::string prefix_;
};

template <>
inline std::string ConfigNode::typeName<double>() { return "a number"; }
template <>
inline std::string ConfigNode::typeName<int>() { return "an integer"; }
template <>
inline std::string ConfigNode::typeName<long>() { return "an integer"; }
template <>
inline std::string ConfigNode::typeName<unsigned long>() { return "a non-negative integer"; }
template <>
inline std::string ConfigNode::typeName<bool>() { return "a boolean (true/false)"; }
template <>
inline std::string ConfigNode::typeName<std::string>() { return "a string"; }
template <>
inline std::string ConfigNode::typeName<std::vector<double>>() { return "a list of numbers"; }
template <>
inline std::string ConfigNode::typeName<std::vector<std::string>>() { return "a list of strings"; }
/// get<YAML::Node>: any value, for readers that walk nested lists themselves (and so mark the key read).
template <>
inline std::string ConfigNode::typeName<YAML::Node>() { return "a YAML value"; }

/// Join strings with ", " (for "allowed: ..." messages).
std::string joinWords(const std::vector<std::string>& words);

}  // namespace aerobat::core
