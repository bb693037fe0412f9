#include "canyon/config/config_tree.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>

#include "canyon/config/yaml_document.hpp"

namespace canyon::config {

Node Node::null(SourceLocation where) { return Node(Kind::kNull, std::move(where)); }

Node Node::scalar(std::string text, bool quoted, SourceLocation where) {
  Node node(Kind::kScalar, std::move(where));
  node.text_ = std::move(text);
  node.quoted_ = quoted;
  return node;
}

Node Node::sequence(SourceLocation where) { return Node(Kind::kSequence, std::move(where)); }

Node Node::map(SourceLocation where) { return Node(Kind::kMap, std::move(where)); }

const std::string& Node::text() const {
  if (!is_scalar()) throw InternalError("config::Node::text() on a non-scalar node");
  return text_;
}

const std::vector<Node>& Node::items() const {
  if (!is_sequence()) throw InternalError("config::Node::items() on a non-sequence node");
  return items_;
}

const std::vector<Node::Entry>& Node::entries() const {
  if (!is_map()) throw InternalError("config::Node::entries() on a non-map node");
  return entries_;
}

const Node* Node::find(std::string_view key) const {
  for (const Entry& entry : entries_) {
    if (entry.first == key) return &entry.second;
  }
  return nullptr;
}

Node* Node::find(std::string_view key) {
  return const_cast<Node*>(static_cast<const Node&>(*this).find(key));
}

Node* Node::item(std::size_t index) { return index < items_.size() ? &items_[index] : nullptr; }

void Node::set_item(std::size_t index, Node value) {
  if (index >= items_.size()) throw InternalError("config::Node::set_item() past the end");
  value.set_key_path(where_.key + "[" + std::to_string(index) + "]");
  items_[index] = std::move(value);
}

void Node::set(std::string key, Node value) {
  if (!is_map()) throw InternalError("config::Node::set() on a non-map node");
  value.set_key_path(child_key_path(where_.key, key));
  if (Node* existing = find(key)) {
    *existing = std::move(value);
  } else {
    entries_.emplace_back(std::move(key), std::move(value));
  }
}

bool Node::erase(std::string_view key) {
  const auto it = std::find_if(entries_.begin(), entries_.end(),
                               [&](const Entry& entry) { return entry.first == key; });
  if (it == entries_.end()) return false;
  entries_.erase(it);
  return true;
}

void Node::append(Node value) {
  if (!is_sequence()) throw InternalError("config::Node::append() on a non-sequence node");
  value.set_key_path(where_.key + "[" + std::to_string(items_.size()) + "]");
  items_.push_back(std::move(value));
}

void Node::set_origin(const SourceLocation& origin) {
  where_.file = origin.file;
  where_.line = origin.line;
  where_.column = origin.column;
  for (Node& item : items_) item.set_origin(origin);
  for (Entry& entry : entries_) entry.second.set_origin(origin);
}

void Node::set_key_path(const std::string& key) {
  where_.key = key;
  for (std::size_t i = 0; i < items_.size(); ++i) {
    items_[i].set_key_path(key + "[" + std::to_string(i) + "]");
  }
  for (Entry& entry : entries_) entry.second.set_key_path(child_key_path(key, entry.first));
}

bool operator==(const Node& a, const Node& b) {
  return a.kind_ == b.kind_ && a.directive_ == b.directive_ && a.text_ == b.text_ &&
         a.quoted_ == b.quoted_ && a.items_ == b.items_ && a.entries_ == b.entries_;
}

std::string child_key_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

namespace {

/// One step of an override path: a map key, or a sequence index.
struct PathStep {
  std::string key;
  std::optional<std::size_t> index;
};

/// `key ( '.' key | '[' index ']' )*`; a key is a non-empty run without `.`, `[` or `]`.
std::vector<PathStep> parse_path(std::string_view path, const SourceLocation& where) {
  const auto bad = [&](const std::string& why) {
    return InputError(where, "bad key path '" + std::string(path) + "': " + why);
  };
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (true) {
    const std::size_t key_end = std::min(path.find_first_of(".[]", i), path.size());
    if (key_end == i) throw bad("empty key");
    steps.push_back({std::string(path.substr(i, key_end - i)), std::nullopt});
    i = key_end;
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string_view::npos) throw bad("missing ']'");
      const std::string_view digits = path.substr(i + 1, close - i - 1);
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
      if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size()) {
        throw bad("index '" + std::string(digits) + "' is not a non-negative integer");
      }
      steps.push_back({"", index});
      i = close + 1;
    }
    if (i == path.size()) return steps;
    if (path[i] != '.') throw bad(std::string("unexpected '") + path[i] + "'");
    ++i;
  }
}

std::string message_without_location(const InputError& e) {
  const std::string what = e.what();
  if (!e.where()) return what;
  return what.substr(std::min(what.size(), e.where()->describe().size() + 2));
}

std::string kind_name(const Node& node) {
  switch (node.kind()) {
    case Node::Kind::kNull:
      return "null";
    case Node::Kind::kScalar:
      return "a scalar";
    case Node::Kind::kSequence:
      return "a sequence";
    case Node::Kind::kMap:
      return "a map";
  }
  return "?";
}

void emit(YAML::Emitter& out, const Node& node) {
  switch (node.kind()) {
    case Node::Kind::kNull:
      out << YAML::Null;
      return;
    case Node::Kind::kScalar:
      if (node.quoted()) out << YAML::DoubleQuoted;
      out << node.text();
      return;
    case Node::Kind::kSequence: {
      // `position_m: [0.1, 0.2, 0.0]` reads better than three lines.
      const bool flat = std::all_of(node.items().begin(), node.items().end(),
                                    [](const Node& item) { return item.is_scalar(); });
      if (flat) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const Node& item : node.items()) emit(out, item);
      out << YAML::EndSeq;
      return;
    }
    case Node::Kind::kMap:
      if (node.entries().empty()) out << YAML::Flow;
      out << YAML::BeginMap;
      for (const auto& [key, value] : node.entries()) {
        out << YAML::Key << key << YAML::Value;
        emit(out, value);
      }
      out << YAML::EndMap;
      return;
  }
}

void collect_leaves(const Node& node, std::vector<const Node*>& out) {
  if (node.is_sequence() && !node.items().empty()) {
    for (const Node& item : node.items()) collect_leaves(item, out);
  } else if (node.is_map() && !node.entries().empty()) {
    for (const auto& entry : node.entries()) collect_leaves(entry.second, out);
  } else {
    out.push_back(&node);
  }
}

}  // namespace

void apply_override(Node& root, std::string_view assignment, const SourceLocation& origin) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    throw InputError(origin, "expected key.path=value, got '" + std::string(assignment) + "'");
  }
  const std::string_view path = assignment.substr(0, eq);
  const std::string_view text = assignment.substr(eq + 1);
  SourceLocation where = origin;
  where.key = std::string(path);
  const std::vector<PathStep> steps = parse_path(path, where);

  Node value = Node::null(where);
  const std::size_t first = text.find_first_not_of(" \t");
  const std::string_view trimmed =
      first == std::string_view::npos
          ? std::string_view()
          : text.substr(first, text.find_last_not_of(" \t") + 1 - first);
  if (trimmed == "!delete") {
    // yaml-cpp drops the tag of a document that is only `!delete`.
    value.set_directive(Node::Directive::kDelete);
  } else {
    try {
      value = parse_document(text, origin.file);
    } catch (const InputError& e) {
      // The parser located the error inside the value text; the user needs the assignment.
      throw InputError(where, "value '" + std::string(text) +
                                  "' is not valid YAML: " + message_without_location(e));
    }
  }
  value.set_origin(origin);
  // The value replaces wholesale anyway; `!delete` at its top removes the key instead, and
  // one inside it has nothing to remove (resolve_directives says so).
  const bool remove = value.directive() == Node::Directive::kDelete;
  if (remove) {
    value.set_directive(Node::Directive::kMerge);
  } else {
    try {
      resolve_directives(value);
    } catch (const InputError& e) {
      throw InputError(where, "value '" + std::string(text) + "': " + message_without_location(e));
    }
  }

  // Edit a copy so that a failed assignment leaves `root` untouched (config trees are small).
  Node edited = root;
  Node* node = &edited;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PathStep& step = steps[i];
    const bool last = i + 1 == steps.size();
    const std::string& here = node->location().key;
    const std::string at = here.empty() ? "the root" : "'" + here + "'";
    if (step.index) {
      if (!node->is_sequence()) {
        throw InputError(where, "cannot index " + at + ": it is " + kind_name(*node));
      }
      if (*step.index >= node->items().size()) {
        throw InputError(where, "index " + std::to_string(*step.index) + " is past the end of " +
                                    at + " (" + std::to_string(node->items().size()) + " items)");
      }
      if (last && remove) {
        throw InputError(where, "'!delete' removes a map key, not a sequence item");
      }
      if (last) {
        node->set_item(*step.index, std::move(value));
      } else {
        node = node->item(*step.index);
      }
      continue;
    }
    if (remove && (node->is_null() || (node->is_map() && node->find(step.key) == nullptr))) {
      throw InputError(where, "'!delete': there is no '" + std::string(path) + "' to delete");
    }
    if (node->is_null()) {  // `wind:` with nothing under it becomes a map
      SourceLocation created = origin;
      created.key = here;
      *node = Node::map(std::move(created));
    }
    if (!node->is_map()) {
      throw InputError(where, "cannot set key '" + step.key + "' inside " + at + ": it is " +
                                  kind_name(*node) + ", not a map");
    }
    if (last && remove) {
      node->erase(step.key);
    } else if (last) {
      node->set(step.key, std::move(value));
    } else {
      if (node->find(step.key) == nullptr) node->set(step.key, Node::map(origin));
      node = node->find(step.key);
    }
  }
  root = std::move(edited);
}

std::string to_yaml(const Node& node) {
  YAML::Emitter out;
  emit(out, node);
  return std::string(out.c_str()) + "\n";
}

std::vector<const Node*> leaves(const Node& root) {
  std::vector<const Node*> out;
  collect_leaves(root, out);
  return out;
}

std::string describe_leaves(const Node& root) {
  std::string out;
  for (const Node* leaf : leaves(root)) {
    YAML::Emitter value;
    emit(value, *leaf);
    const SourceLocation& where = leaf->location();
    out += where.key + ": " + value.c_str() + "  # " + where.file;
    if (where.line > 0) out += ':' + std::to_string(where.line);
    out += "\n";
  }
  return out;
}

}  // namespace canyon::config
