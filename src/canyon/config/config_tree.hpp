#pragma once
/// Config layer: YAML fragments (sim / vehicle / flight system) composed into one tree with
/// `include:` and command-line `--set` overrides, then read into typed values. Every node
/// remembers where its final value was written, so a bad value is reported as
/// `scenario.yaml:12:5: vehicle.mass_kg: expected a number, got 'abc'`.
/// File format and merge rules: docs/config.md.
///
/// Inputs: YAML files or strings, `key.path[i]=value` assignments.
/// Outputs: a `Node` tree; typed values through `MapReader`; `to_yaml` / `leaves` for
/// `canyon describe`. Errors: canyon::InputError carrying a SourceLocation.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "canyon/core/error.hpp"

namespace canyon::config {

/// One value of a config document: null, scalar, sequence or map. Scalars keep their text
/// as written; interpretation (number, bool, ...) happens when a MapReader asks for a type.
/// Maps keep document order. A node's location key path always matches its position in
/// the tree: `set` and `append` rewrite the key paths of the subtree they insert.
class Node {
 public:
  enum class Kind { kNull, kScalar, kSequence, kMap };
  using Entry = std::pair<std::string, Node>;
  /// How a map value combines with what files merged before it set under the same key
  /// (YAML tags `!replace` / `!delete`; docs/config.md, "Replacing and deleting inherited
  /// keys"). Only trees still being merged carry anything but kMerge: load_file,
  /// parse_string and apply_override resolve them.
  enum class Directive {
    kMerge,    ///< untagged: maps merge key by key, anything else replaces
    kReplace,  ///< `!replace`: replaces the inherited value wholesale, maps included
    kDelete,   ///< `!delete` (a null): removes the inherited key; nothing removed yet
    kDeleted,  ///< a `!delete` that has removed an inherited value
  };

  static Node null(SourceLocation where);
  /// `quoted` is true for quoted and block scalars: they are always strings, never numbers.
  static Node scalar(std::string text, bool quoted, SourceLocation where);
  static Node sequence(SourceLocation where);
  static Node map(SourceLocation where);

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::kNull; }
  bool is_scalar() const { return kind_ == Kind::kScalar; }
  bool is_sequence() const { return kind_ == Kind::kSequence; }
  bool is_map() const { return kind_ == Kind::kMap; }
  const SourceLocation& location() const { return where_; }
  Directive directive() const { return directive_; }
  void set_directive(Directive directive) { directive_ = directive; }

  /// Scalar text. Precondition: is_scalar() (else InternalError).
  const std::string& text() const;
  bool quoted() const { return quoted_; }
  /// Sequence items. Precondition: is_sequence().
  const std::vector<Node>& items() const;
  /// Map entries in document order. Precondition: is_map().
  const std::vector<Entry>& entries() const;

  /// The value under `key`, or nullptr when absent or this is not a map.
  const Node* find(std::string_view key) const;
  Node* find(std::string_view key);
  /// Sequence item `index`, or nullptr when past the end or this is not a sequence.
  Node* item(std::size_t index);

  /// Map only: replaces the value under `key` in place, or appends it.
  void set(std::string key, Node value);
  /// Map only: removes `key`; returns whether it was present.
  bool erase(std::string_view key);
  /// Sequence only.
  void append(Node value);
  /// Sequence only: replaces item `index` (precondition: index < size).
  void set_item(std::size_t index, Node value);

  /// Sets file, line and column of this node and every descendant; key paths stay.
  /// Used for values that came from elsewhere, such as a `--set` on the command line.
  void set_origin(const SourceLocation& origin);
  /// Sets this node's location only (descendants keep theirs). Keep `where.key` equal to
  /// the node's position.
  void set_location(SourceLocation where) { where_ = std::move(where); }

  /// Compares values only (kind, text, quoting, directive, children), not locations.
  friend bool operator==(const Node& a, const Node& b);

 private:
  Node(Kind kind, SourceLocation where) : kind_(kind), where_(std::move(where)) {}
  void set_key_path(const std::string& key);

  Kind kind_;
  Directive directive_ = Directive::kMerge;
  SourceLocation where_;
  std::string text_;
  bool quoted_ = false;
  std::vector<Node> items_;
  std::vector<Entry> entries_;
};

/// The key path of `key` inside a map at `parent` ("" is the root): "a.b" + "c" -> "a.b.c".
std::string child_key_path(const std::string& parent, std::string_view key);

struct LoadOptions {
  /// Directories tried, in order, for an include not found next to the including file
  /// (e.g. the repository root, so any fragment can say `include: vehicles/x500.yaml`).
  std::vector<std::filesystem::path> search_paths;
};

/// Parses one YAML document from `file` and resolves its top-level `include:`
/// (a string or a list of strings). Included documents merge first, in the listed order,
/// then the file's own keys override: maps merge recursively, anything else replaces;
/// `key: !replace value` replaces even a map, `key: !delete` removes the inherited key, at
/// any depth of includes. Throws InputError for unreadable files, malformed YAML, duplicate
/// keys, more than one document, missing includes, include cycles, unknown tags and a
/// `!delete` of a key no earlier file sets.
Node load_file(const std::filesystem::path& file, const LoadOptions& opts = {});

/// Like load_file for inline text; `name` stands for the file in locations. Relative
/// includes resolve against the directory part of `name` (if any), then `search_paths`.
Node parse_string(std::string_view text, std::string name, const LoadOptions& opts = {});

/// Merges `over` into `base` the way includes merge: maps merge key by key, anything else
/// (scalar, sequence, null, or a change of kind) replaces. Both must be maps. Directives
/// stay in the result (a `!delete` as a marker, a `!replace` on its value) so that `base`
/// can itself be merged over earlier files; resolve_directives finishes the tree.
void merge_into(Node& base, const Node& over);

/// Finishes a merged tree: drops `!delete` markers that removed something and clears
/// `!replace`. Throws InputError at a `!delete` that removed nothing (no earlier file sets
/// that key: a typo must not pass silently) or that is a sequence item.
void resolve_directives(Node& root);

/// Applies a command-line assignment `a.b[2].c=value` to `root`. The value is parsed as
/// YAML (`x=[1,2,3]` sets a sequence) and replaces what was there, maps included
/// (`x=!replace {...}` says the same); `a.b=!delete` removes the key `b` (an error if it is
/// absent or a sequence item). Missing
/// intermediate maps are created; an index past the end of a sequence, a path through a
/// scalar, or a malformed assignment is an InputError at `origin`. The new nodes are located
/// at `origin` (e.g. file "--set") with their own key paths. On error `root` is unchanged;
/// on success references into `root` are invalidated.
void apply_override(Node& root, std::string_view assignment, const SourceLocation& origin);

/// The tree as block YAML (sequences of scalars in flow style); parsing it again gives an
/// equal tree.
std::string to_yaml(const Node& node);

/// Every leaf (scalar, null, empty map or empty sequence) in document order, for listing
/// where each final value was written. Pointers into `root`.
std::vector<const Node*> leaves(const Node& root);

/// One line per leaf: `vehicle.mass_kg: 1.5  # vehicle.yaml:3`.
std::string describe_leaves(const Node& root);

/// Accepted interval for a number. Unset bounds are open-ended.
struct Range {
  std::optional<double> min = std::nullopt;
  std::optional<double> max = std::nullopt;
  bool min_exclusive = false;
  bool max_exclusive = false;

  bool contains(double value) const;
  /// e.g. "> 0 and <= 10".
  std::string describe() const;
};

/// Conversion of a node to T. Specialised for double, int, bool, std::string,
/// Eigen::Vector3d, std::vector<T> and std::array<T, N>. Numbers must be plain (unquoted),
/// finite and inside `range`; for containers the range applies to each element.
template <typename T>
struct Decode;

template <typename T>
T decode(const Node& node, const Range& range = {}) {
  return Decode<T>::from(node, range);
}

template <>
struct Decode<double> {
  static double from(const Node& node, const Range& range);
};
template <>
struct Decode<int> {
  static int from(const Node& node, const Range& range);
};
/// Only `true` / `false` (YAML 1.2 core schema): `yes`, `on` and friends are errors.
template <>
struct Decode<bool> {
  static bool from(const Node& node, const Range& range);
};
template <>
struct Decode<std::string> {
  static std::string from(const Node& node, const Range& range);
};

namespace detail {
/// Throws InputError unless `node` is a sequence, with `size` items when given.
const std::vector<Node>& expect_sequence(const Node& node, std::optional<std::size_t> size);
}  // namespace detail

template <typename T>
struct Decode<std::vector<T>> {
  static std::vector<T> from(const Node& node, const Range& range) {
    std::vector<T> out;
    for (const Node& item : detail::expect_sequence(node, std::nullopt)) {
      out.push_back(decode<T>(item, range));
    }
    return out;
  }
};

template <typename T, std::size_t N>
struct Decode<std::array<T, N>> {
  static std::array<T, N> from(const Node& node, const Range& range) {
    const std::vector<Node>& items = detail::expect_sequence(node, N);
    std::array<T, N> out;
    for (std::size_t i = 0; i < N; ++i) out[i] = decode<T>(items[i], range);
    return out;
  }
};

/// A 3-element sequence `[x, y, z]`.
template <>
struct Decode<Eigen::Vector3d> {
  static Eigen::Vector3d from(const Node& node, const Range& range) {
    const auto v = decode<std::array<double, 3>>(node, range);
    return {v[0], v[1], v[2]};
  }
};

/// Typed, tracked reading of one map. Every key a reader is asked for is recorded, and
/// `finish()` rejects keys that were present but never read, with a spelling suggestion:
/// a typo in a config file must not silently fall back to a default.
///
///   MapReader r(root);
///   MapReader vehicle = r.map("vehicle");
///   const double mass_kg = vehicle.required<double>("mass_kg", {.min = 0, .min_exclusive = true});
///   r.finish();  // checks `r` and every reader made from it
///
/// The node must outlive the reader. Child readers share the root's record.
class MapReader {
 public:
  /// `node` must be a map; null counts as an empty map (`aero:` with nothing under it).
  explicit MapReader(const Node& node);

  template <typename T>
  T required(std::string_view key, const Range& range = {}) {
    const Node* node = take(key);
    if (node == nullptr) throw_missing(key);
    return decode<T>(*node, range);
  }

  /// Absent -> nullopt. A present null is an error, not "absent".
  template <typename T>
  std::optional<T> maybe(std::string_view key, const Range& range = {}) {
    const Node* node = take(key);
    if (node == nullptr) return std::nullopt;
    return decode<T>(*node, range);
  }

  /// Absent -> `fallback` (not range-checked: defaults are the programmer's, not input).
  template <typename T>
  T optional(std::string_view key, T fallback, const Range& range = {}) {
    std::optional<T> value = maybe<T>(key, range);
    return value ? std::move(*value) : std::move(fallback);
  }

  /// A string that must be one of `options`.
  std::string choice(std::string_view key, const std::vector<std::string_view>& options);
  std::string choice(std::string_view key, const std::vector<std::string_view>& options,
                     std::string_view fallback);
  /// Same, returning the index into `options` (for mapping onto an enum).
  std::size_t choice_index(std::string_view key, const std::vector<std::string_view>& options);
  std::size_t choice_index(std::string_view key, const std::vector<std::string_view>& options,
                           std::size_t fallback);

  /// A required child map.
  MapReader map(std::string_view key);
  /// A child map that may be absent (then every read from it gives its default).
  MapReader optional_map(std::string_view key);
  /// A required sequence (possibly empty).
  const std::vector<Node>& sequence(std::string_view key);
  /// A required sequence whose items are all maps, one tracked reader each.
  std::vector<MapReader> maps(std::string_view key);
  /// The raw node under a required key, for types this layer does not know.
  const Node& node(std::string_view key);

  /// Whether `key` is present. Does not count as reading it, but it is offered as a
  /// suggestion for misspelt keys.
  bool has(std::string_view key);
  /// Accepts `key` without reading it (e.g. read by another component from the same map).
  MapReader& allow(std::string_view key);

  /// Throws one InputError listing every key of this map and of every map read through
  /// it that was present but neither read nor allowed.
  void finish() const;

  const SourceLocation& location() const;

 private:
  struct Log;
  MapReader(std::shared_ptr<Log> log, std::size_t parent, const Node* node, SourceLocation where);
  const Node* take(std::string_view key);
  [[noreturn]] void throw_missing(std::string_view key) const;
  std::size_t checked_choice(std::string_view key, const std::vector<std::string_view>& options,
                             std::optional<std::size_t> fallback);

  // Shared so that child readers stay valid if the root reader goes away first.
  std::shared_ptr<Log> log_;
  std::size_t id_;
};

}  // namespace canyon::config
