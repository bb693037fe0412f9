#include "canyon/config/yaml_document.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace canyon::config {
namespace {

namespace fs = std::filesystem;

/// Builds our Node tree straight from yaml-cpp's parse events. Going through events rather
/// than YAML::Node gives every node its mark, tells quoted from plain scalars, and lets us
/// reject duplicate keys, which YAML::Load accepts silently.
class TreeBuilder : public YAML::EventHandler {
 public:
  explicit TreeBuilder(std::string file) : file_(std::move(file)) {}

  std::optional<Node>& root() { return root_; }
  const std::optional<InputError>& deferred_error() const { return deferred_; }
  const YAML::Mark& document_mark() const { return document_mark_; }

  void OnDocumentStart(const YAML::Mark& mark) override { document_mark_ = mark; }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (!accept_value(mark)) return;
    add(Node::null(located(at_key(mark))), anchor);
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (!accept_value(mark)) return;
    // The copy keeps the file and line of the anchored value: that is where it was written.
    add(anchors_.at(anchor), YAML::NullAnchor);
  }

  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    if (deferred_) return;
    if (expecting_key()) {
      if (!untagged(tag, true)) {
        throw InputError(located(mark), "a map key cannot carry a tag ('" + shown(tag) + "')");
      }
      begin_key(mark, value);
      return;
    }
    const Node::Directive directive = directive_of(tag, located(mark));
    if (directive == Node::Directive::kDelete) {
      // `key: !delete` comes as an empty scalar, `key: !delete null` as "null".
      if (!value.empty() && value != "~" && value != "null" && value != "Null" && value != "NULL") {
        throw InputError(located(at_key(mark)), "'!delete' takes no value (write `key: !delete`)");
      }
      Node marker = Node::null(located(at_key(mark)));
      marker.set_directive(directive);
      add(std::move(marker), anchor);
      return;
    }
    if (directive == Node::Directive::kReplace) {
      throw InputError(located(mark),
                       "'!replace' applies to a map or a sequence (a scalar always replaces)");
    }
    // yaml-cpp tags quoted and block scalars "!" (non-specific) and `!!str` as the full tag.
    const bool quoted = tag == "!" || tag == kStringTag;
    add(Node::scalar(value, quoted, located(mark)), anchor);
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    if (!accept_value(mark)) return;
    open_.push_back(
        {collection(Node::sequence(located(at_key(mark))), tag), anchor, std::nullopt, {}});
  }
  void OnSequenceEnd() override { close(); }

  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    if (!accept_value(mark)) return;
    open_.push_back({collection(Node::map(located(at_key(mark))), tag), anchor, std::nullopt, {}});
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    Node node;
    YAML::anchor_t anchor;
    std::optional<std::string> key;  ///< maps: the key whose value comes next
    YAML::Mark key_mark;
  };

  static constexpr std::string_view kStringTag = "tag:yaml.org,2002:str";
  static constexpr std::string_view kStandardPrefix = "tag:yaml.org,2002:";

  /// yaml-cpp reports an untagged plain node as "?" and a quoted or block scalar as "!";
  /// `!!str` on a scalar only says what quoting says.
  static bool untagged(const std::string& tag, bool scalar) {
    return tag.empty() || tag == "?" || tag == "!" || (scalar && tag == kStringTag);
  }

  /// A tag as the user wrote it: `!!int` rather than yaml-cpp's expanded form.
  static std::string shown(const std::string& tag) {
    if (tag.rfind(kStandardPrefix, 0) == 0) return "!!" + tag.substr(kStandardPrefix.size());
    return tag;
  }

  /// The merge directive a value's tag asks for; any other tag is an error, so a misspelt
  /// `!replace` does not silently merge.
  /// `where` is the node's location (a scalar's own, a collection's key).
  static Node::Directive directive_of(const std::string& tag, const SourceLocation& where) {
    if (untagged(tag, true)) return Node::Directive::kMerge;
    if (tag == "!replace") return Node::Directive::kReplace;
    if (tag == "!delete") return Node::Directive::kDelete;
    throw InputError(where, "unknown tag '" + shown(tag) + "' (known: !replace, !delete)");
  }

  static Node collection(Node node, const std::string& tag) {
    if (tag == kStringTag) throw InputError(node.location(), "'!!str' on a collection");
    const Node::Directive directive = directive_of(tag, node.location());
    if (directive == Node::Directive::kDelete) {
      throw InputError(node.location(), "'!delete' takes no value (write `key: !delete`)");
    }
    node.set_directive(directive);
    return node;
  }

  bool expecting_key() const {
    return !open_.empty() && open_.back().node.is_map() && !open_.back().key;
  }

  /// Keys become part of dotted key paths, so only scalar keys make sense. A collection or
  /// null where a key belongs stops the build, but the error waits until the document has
  /// parsed: yaml-cpp reports an unterminated `[1,` as a sequence-keyed map before it
  /// reports the missing `]`, and the syntax error is the one the user needs.
  bool accept_value(const YAML::Mark& mark) {
    if (deferred_) return false;
    if (!expecting_key()) return true;
    deferred_ = InputError(located(mark), "map keys must be plain scalars");
    return false;
  }

  void begin_key(const YAML::Mark& mark, const std::string& key) {
    Open& top = open_.back();
    if (const Node* first = top.node.find(key)) {
      SourceLocation where = located(mark);
      where.key = child_key_path(top.node.location().key, key);
      throw InputError(where, "duplicate key '" + key + "' (first set at line " +
                                  std::to_string(first->location().line) + ")");
    }
    top.key = key;
    top.key_mark = mark;
  }

  /// Map values that are collections or null are located at their key: a block map starts
  /// on the line after `aero:`, and an empty value's mark is the next token's. Scalars keep
  /// their own mark, which is where a wrong value is.
  YAML::Mark at_key(const YAML::Mark& mark) const {
    return !open_.empty() && open_.back().key ? open_.back().key_mark : mark;
  }

  /// Location of the node starting at `mark`, with the key path it will have.
  SourceLocation located(const YAML::Mark& mark) const {
    std::string key;
    if (!open_.empty()) {
      const Open& top = open_.back();
      key = top.node.is_map()
                ? child_key_path(top.node.location().key, top.key.value_or(""))
                : top.node.location().key + "[" + std::to_string(top.node.items().size()) + "]";
    }
    return {file_, mark.line + 1, mark.column + 1, std::move(key)};
  }

  void add(Node node, YAML::anchor_t anchor) {
    if (anchor != YAML::NullAnchor) anchors_.insert_or_assign(anchor, node);
    if (open_.empty()) {
      root_ = std::move(node);
      return;
    }
    Open& top = open_.back();
    if (top.node.is_map()) {
      top.node.set(*top.key, std::move(node));
      top.key.reset();
    } else {
      top.node.append(std::move(node));
    }
  }

  void close() {
    if (deferred_) return;
    Open done = std::move(open_.back());
    open_.pop_back();
    add(std::move(done.node), done.anchor);
  }

  std::string file_;
  std::vector<Open> open_;
  std::optional<Node> root_;
  std::map<YAML::anchor_t, Node> anchors_;
  YAML::Mark document_mark_;
  std::optional<InputError> deferred_;
};

std::string read_file(const fs::path& file, const SourceLocation& requested_at) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(requested_at, "cannot read file '" + file.string() + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class IncludeResolver {
 public:
  explicit IncludeResolver(const LoadOptions& opts) : opts_(opts) {}

  /// `requested_at` is the include entry (or the caller) asking for `file`.
  Node load(const fs::path& file, const SourceLocation& requested_at) {
    const fs::path canonical = fs::weakly_canonical(file);
    for (std::size_t i = 0; i < chain_.size(); ++i) {
      if (chain_[i].canonical != canonical) continue;
      std::string cycle;
      for (std::size_t j = i; j < chain_.size(); ++j) cycle += chain_[j].name + " -> ";
      throw InputError(requested_at, "include cycle: " + cycle + file.generic_string());
    }
    Node document = parse_document(read_file(file, requested_at), file.generic_string());
    chain_.push_back({canonical, file.generic_string()});
    const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
    Node merged = resolve(std::move(document), dir);
    chain_.pop_back();
    return merged;
  }

  /// Replaces a top-level `include:` by the merged included documents, then merges the
  /// document's own keys over them. `dir` is where relative includes are tried first
  /// (empty: only the search paths).
  Node resolve(Node document, const fs::path& dir) {
    const Node* include = document.is_map() ? document.find("include") : nullptr;
    if (include == nullptr) return document;

    std::vector<Node> names;
    if (include->is_scalar()) {
      names.push_back(*include);
    } else if (include->is_sequence()) {
      names = include->items();
    }
    const bool all_scalars =
        std::all_of(names.begin(), names.end(), [](const Node& name) { return name.is_scalar(); });
    if (names.empty() || !all_scalars) {
      throw InputError(include->location(), "expected a file name or a list of file names");
    }

    Node merged = Node::map(document.location());
    for (const Node& name : names) {
      Node included = load(find(name, dir), name.location());
      if (included.is_null()) continue;  // an empty fragment adds nothing
      if (!included.is_map()) {
        throw InputError(included.location(), "an included file must hold a map");
      }
      merge_into(merged, included);
    }
    document.erase("include");
    merge_into(merged, document);
    return merged;
  }

 private:
  struct Loading {
    fs::path canonical;
    std::string name;
  };

  fs::path find(const Node& name, const fs::path& dir) const {
    const fs::path wanted(name.text());
    std::vector<fs::path> candidates;
    if (wanted.is_absolute()) {
      candidates.push_back(wanted);
    } else {
      if (!dir.empty()) candidates.push_back(dir / wanted);
      for (const fs::path& search : opts_.search_paths) candidates.push_back(search / wanted);
    }
    std::string tried;
    for (const fs::path& candidate : candidates) {
      if (fs::is_regular_file(candidate)) return candidate.lexically_normal();
      tried += (tried.empty() ? "" : ", ") + candidate.lexically_normal().generic_string();
    }
    throw InputError(name.location(),
                     "cannot find include file '" + name.text() + "' (tried: " + tried + ")");
  }

  const LoadOptions& opts_;
  std::vector<Loading> chain_;
};

}  // namespace

// Directives keep their marks through merging so that merging stays associative: the
// result is as if every file were applied in include order (depth first), whichever file
// the including happens in. A `!delete` therefore stays as a marker that also removes the
// key from files merged under this one later, and a value set over that marker, or
// tagged `!replace`, keeps replacing wholesale at every outer level.
void merge_into(Node& base, const Node& over) {
  using Directive = Node::Directive;
  for (const auto& [key, value] : over.entries()) {
    Node* existing = base.find(key);
    const bool deleted_here = existing != nullptr && (existing->directive() == Directive::kDelete ||
                                                      existing->directive() == Directive::kDeleted);
    if (value.directive() == Directive::kDelete || value.directive() == Directive::kDeleted) {
      const bool removes_something =
          value.directive() == Directive::kDeleted ||
          (existing != nullptr && existing->directive() != Directive::kDelete);
      Node marker = value;
      marker.set_directive(removes_something ? Directive::kDeleted : Directive::kDelete);
      base.set(key, std::move(marker));
    } else if (existing != nullptr && existing->is_map() && value.is_map() &&
               value.directive() == Directive::kMerge) {
      merge_into(*existing, value);  // a `!replace` map stays one
    } else {
      Node replacement = value;
      if (deleted_here && replacement.directive() == Directive::kMerge) {
        replacement.set_directive(Directive::kReplace);  // what came before the delete stays gone
      }
      base.set(key, std::move(replacement));
    }
  }
  base.set_location(over.location());
}

void resolve_directives(Node& root) {
  using Directive = Node::Directive;
  if (root.directive() == Directive::kDelete) {
    throw InputError(root.location(), "'!delete': no earlier file sets '" + root.location().key +
                                          "', so there is nothing to delete");
  }
  if (root.directive() == Directive::kReplace) root.set_directive(Directive::kMerge);
  if (root.is_sequence()) {
    for (std::size_t i = 0; i < root.items().size(); ++i) {
      Node& item = *root.item(i);
      if (item.directive() == Directive::kDelete || item.directive() == Directive::kDeleted) {
        throw InputError(item.location(), "'!delete' removes a map key, not a sequence item");
      }
      resolve_directives(item);
    }
  } else if (root.is_map()) {
    std::vector<std::string> removed;
    for (const auto& [key, value] : root.entries()) {
      if (value.directive() == Directive::kDeleted) removed.push_back(key);
    }
    for (const std::string& key : removed) root.erase(key);
    for (const auto& entry : root.entries()) resolve_directives(*root.find(entry.first));
  }
}

Node parse_document(std::string_view text, const std::string& file) {
  std::istringstream in{std::string(text)};
  YAML::Parser parser(in);
  TreeBuilder builder(file);
  try {
    if (!parser.HandleNextDocument(builder)) return Node::null({file, 1, 1, ""});
    if (builder.deferred_error()) throw *builder.deferred_error();
    TreeBuilder extra(file);
    if (parser.HandleNextDocument(extra)) {
      const YAML::Mark& mark = extra.document_mark();
      throw InputError({file, mark.line + 1, mark.column + 1, ""},
                       "expected one YAML document, found another");
    }
  } catch (const YAML::Exception& e) {
    const bool known = !e.mark.is_null();
    throw InputError({file, known ? e.mark.line + 1 : 0, known ? e.mark.column + 1 : 0, ""},
                     "malformed YAML: " + e.msg);
  }
  if (!builder.root()) return Node::null({file, 1, 1, ""});
  return std::move(*builder.root());
}

Node load_file(const std::filesystem::path& file, const LoadOptions& opts) {
  Node root = IncludeResolver(opts).load(file, {file.generic_string(), 0, 0, ""});
  resolve_directives(root);
  return root;
}

Node parse_string(std::string_view text, std::string name, const LoadOptions& opts) {
  const fs::path dir = fs::path(name).parent_path();
  Node root = IncludeResolver(opts).resolve(parse_document(text, name), dir);
  resolve_directives(root);
  return root;
}

}  // namespace canyon::config
