#include "canyon/runtime/registry.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "canyon/core/error.hpp"
#include "canyon/core/text.hpp"

namespace canyon::runtime {

std::string_view to_string(VariableKind kind) {
  switch (kind) {
    case VariableKind::kParameter: return "parameter";
    case VariableKind::kInput: return "input";
    case VariableKind::kOutput: return "output";
    case VariableKind::kState: return "state";
  }
  return "?";
}

std::string_view to_string(ScalarType type) {
  switch (type) {
    case ScalarType::kDouble: return "double";
    case ScalarType::kInt: return "int";
    case ScalarType::kBool: return "bool";
  }
  return "?";
}

double Variable::read() const {
  switch (meta_->type) {
    case ScalarType::kDouble: return *static_cast<const double*>(data_);
    case ScalarType::kInt: return static_cast<double>(*static_cast<const int*>(data_));
    case ScalarType::kBool: return *static_cast<const bool*>(data_) ? 1.0 : 0.0;
  }
  return 0.0;
}

std::string Variable::path() const {
  std::string out;
  out.reserve(path_size());
  append_path(out);
  return out;
}

void Variable::append_path(std::string& out) const {
  out.append(scope_->prefix);
  out.append(meta_->suffix);
}

bool Variable::path_is(std::string_view p) const {
  const std::string_view prefix = scope_->prefix;
  const std::string_view suffix = meta_->suffix;
  return p.size() == prefix.size() + suffix.size() && p.substr(0, prefix.size()) == prefix &&
         p.substr(prefix.size()) == suffix;
}

namespace {

using detail::VariableMeta;
using detail::VariableScope;

/// Splits a path at its first '.': ("uav7", ".fcs.sensors.x"); no '.': (path, "").
std::pair<std::string_view, std::string_view> split_path(std::string_view path) {
  const auto dot = path.find('.');
  if (dot == std::string_view::npos) return {path, {}};
  return {path.substr(0, dot), path.substr(dot)};
}

std::uint64_t mix(std::uint64_t h) {  // murmur3 fmix64
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

std::uint64_t fnv1a(std::uint64_t h, std::string_view s) {
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ULL;

/// Metadata is interned after its strings, so two metas are equal when their string
/// views point at the same pooled characters and the other fields are bitwise equal.
struct MetaHash {
  std::size_t operator()(const VariableMeta* m) const {
    std::uint64_t h = reinterpret_cast<std::uintptr_t>(m->suffix.data());
    h = mix(h ^ reinterpret_cast<std::uintptr_t>(m->unit.data()));
    h = mix(h ^ reinterpret_cast<std::uintptr_t>(m->description.data()));
    h = mix(h ^ std::bit_cast<std::uint64_t>(m->min));
    h = mix(h ^ std::bit_cast<std::uint64_t>(m->max));
    h = mix(h ^ reinterpret_cast<std::uintptr_t>(m->on_written));
    h = mix(h ^ (static_cast<std::uint64_t>(m->type) | static_cast<std::uint64_t>(m->kind) << 8 |
                 static_cast<std::uint64_t>(m->update) << 16 | static_cast<std::uint64_t>(m->writable) << 24));
    return static_cast<std::size_t>(h);
  }
};
struct MetaEq {
  static bool same(std::string_view a, std::string_view b) { return a.data() == b.data() && a.size() == b.size(); }
  bool operator()(const VariableMeta* a, const VariableMeta* b) const {
    return same(a->suffix, b->suffix) && same(a->unit, b->unit) && same(a->description, b->description) &&
           std::bit_cast<std::uint64_t>(a->min) == std::bit_cast<std::uint64_t>(b->min) &&
           std::bit_cast<std::uint64_t>(a->max) == std::bit_cast<std::uint64_t>(b->max) &&
           a->on_written == b->on_written && a->type == b->type && a->kind == b->kind && a->update == b->update &&
           a->writable == b->writable;
  }
};

struct ScopeKey {
  std::string_view prefix;  // pooled
  const void* owner;
  bool operator==(const ScopeKey& o) const { return prefix.data() == o.prefix.data() && owner == o.owner; }
};
struct ScopeHash {
  std::size_t operator()(const ScopeKey& k) const {
    return static_cast<std::size_t>(mix(reinterpret_cast<std::uintptr_t>(k.prefix.data()) ^
                                        mix(reinterpret_cast<std::uintptr_t>(k.owner))));
  }
};

/// A run of consecutive variable indices [first, last).
using IndexRange = std::pair<std::uint32_t, std::uint32_t>;

}  // namespace

struct Registry::Pools {
  // Interned strings: characters in 4 KiB chunks (a longer string gets its own chunk).
  std::vector<std::unique_ptr<char[]>> chunks;
  char* free = nullptr;
  std::size_t left = 0;
  std::unordered_set<std::string_view> strings;

  std::deque<VariableMeta> metas;
  std::unordered_set<const VariableMeta*, MetaHash, MetaEq> meta_index;

  std::deque<VariableScope> scopes;
  std::unordered_map<ScopeKey, const VariableScope*, ScopeHash> scope_index;
  const VariableScope* last_scope = nullptr;

  /// The variables of each first path segment, for `match` on `uav7.*`.
  std::unordered_map<std::string_view, std::vector<IndexRange>> ranges;
  std::vector<IndexRange>* last_ranges = nullptr;
  std::string_view last_ranges_prefix;

  std::string_view intern(std::string_view s) {
    if (s.empty()) return {};
    if (const auto it = strings.find(s); it != strings.end()) return *it;
    constexpr std::size_t kChunk = 4096;
    char* dst = nullptr;
    if (s.size() > kChunk / 4) {
      chunks.push_back(std::make_unique<char[]>(s.size()));
      dst = chunks.back().get();
    } else {
      if (s.size() > left) {
        chunks.push_back(std::make_unique<char[]>(kChunk));
        free = chunks.back().get();
        left = kChunk;
      }
      dst = free;
      free += s.size();
      left -= s.size();
    }
    std::memcpy(dst, s.data(), s.size());
    const std::string_view stored(dst, s.size());
    strings.insert(stored);
    return stored;
  }

  const VariableScope* scope(std::string_view prefix, const void* owner) {
    if (last_scope != nullptr && last_scope->owner == owner && last_scope->prefix == prefix) return last_scope;
    const ScopeKey key{intern(prefix), owner};
    auto [it, inserted] = scope_index.try_emplace(key, nullptr);
    if (inserted) it->second = &scopes.emplace_back(VariableScope{key.prefix, owner});
    last_scope = it->second;
    return last_scope;
  }

  const VariableMeta* meta(VariableMeta m) {
    m.suffix = intern(m.suffix);
    m.unit = intern(m.unit);
    m.description = intern(m.description);
    if (const auto it = meta_index.find(&m); it != meta_index.end()) return *it;
    const VariableMeta* stored = &metas.emplace_back(m);
    meta_index.insert(stored);
    return stored;
  }

  void add_to_ranges(std::string_view prefix, std::uint32_t index) {
    if (last_ranges == nullptr || last_ranges_prefix != prefix) {
      const std::string_view pooled = intern(prefix);
      last_ranges = &ranges[pooled];
      last_ranges_prefix = pooled;
    }
    if (!last_ranges->empty() && last_ranges->back().second == index) {
      ++last_ranges->back().second;
    } else {
      last_ranges->emplace_back(index, index + 1);
    }
  }
};

Registry::Registry() : pools_(std::make_unique<Pools>()) {}
Registry::~Registry() = default;

std::uint64_t Registry::hash_path(std::string_view prefix, std::string_view suffix) {
  return mix(fnv1a(fnv1a(kFnvOffset, prefix), suffix));
}

void Registry::index_insert(std::uint32_t index, std::uint64_t hash) {
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = static_cast<std::size_t>(hash) & mask;
  while (slots_[i] != 0) i = (i + 1) & mask;
  slots_[i] = index + 1;
}

void Registry::grow_index() {
  std::vector<std::uint32_t> old;
  old.swap(slots_);
  slots_.assign(old.empty() ? 64 : 2 * old.size(), 0);
  for (std::size_t k = 0; k < vars_.size(); ++k) {
    const Variable& v = vars_[k];
    index_insert(static_cast<std::uint32_t>(k), hash_path(v.scope_->prefix, v.meta_->suffix));
  }
}

const Variable& Registry::add(const VariableSpec& v) {
  return add(v.path, v.type, v.kind, v.unit, v.description, v.writable, v.data, v.min, v.max, v.update,
             v.on_written, v.owner);
}

const Variable& Registry::add(std::string_view path, ScalarType type, VariableKind kind, std::string_view unit,
                              std::string_view description, bool writable, void* data, double min, double max,
                              ParameterUpdate update, void (*on_written)(const void*, std::string_view),
                              const void* owner) {
  if (find(path) != nullptr) {
    throw InternalError("registry: variable '" + std::string(path) + "' registered twice");
  }
  if (vars_.size() >= std::numeric_limits<std::uint32_t>::max() - 1) {
    throw InternalError("registry: too many variables");
  }
  const auto [prefix, suffix] = split_path(path);
  const VariableScope* scope = pools_->scope(prefix, owner != nullptr ? owner : owner_);
  const VariableMeta* meta = pools_->meta(VariableMeta{.suffix = suffix,
                                                       .unit = unit,
                                                       .description = description,
                                                       .min = min,
                                                       .max = max,
                                                       .on_written = on_written,
                                                       .type = type,
                                                       .kind = kind,
                                                       .update = update,
                                                       .writable = writable});
  const auto index = static_cast<std::uint32_t>(vars_.size());
  const Variable& stored = vars_.emplace_back(Variable(data, meta, scope));
  if (4 * (vars_.size() + 1) > 3 * slots_.size()) {
    grow_index();  // re-indexes every variable, the new one included
  } else {
    index_insert(index, hash_path(prefix, suffix));
  }
  pools_->add_to_ranges(scope->prefix, index);
  return stored;
}

const Variable* Registry::find(std::string_view path) const {
  if (slots_.empty()) return nullptr;
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = static_cast<std::size_t>(mix(fnv1a(kFnvOffset, path))) & mask;
  while (slots_[i] != 0) {
    const Variable& v = vars_[slots_[i] - 1];
    if (v.path_is(path)) return &v;
    i = (i + 1) & mask;
  }
  return nullptr;
}

std::vector<const Variable*> Registry::match(std::string_view pattern) const {
  std::vector<const Variable*> out;
  const auto wildcard = pattern.find_first_of("*?");
  if (wildcard == std::string_view::npos) {  // a plain path matches only itself
    if (const Variable* v = find(pattern)) out.push_back(v);
    return out;
  }
  const auto dot = pattern.find('.');
  if (dot != std::string_view::npos && dot < wildcard) {
    // The first segment is literal: only its variables can match, and their paths start
    // with it, so the rest of the pattern is matched against the rest of the path.
    const auto it = pools_->ranges.find(pattern.substr(0, dot));
    if (it == pools_->ranges.end()) return out;
    const std::string_view rest = pattern.substr(dot);
    for (const auto& [first, last] : it->second) {
      for (std::uint32_t k = first; k < last; ++k) {
        const Variable& v = vars_[k];
        if (glob_match(rest, v.meta_->suffix)) out.push_back(&v);
      }
    }
    return out;
  }
  std::string path;
  for (const Variable& v : vars_) {
    path.clear();
    v.append_path(path);
    if (glob_match(pattern, path)) out.push_back(&v);
  }
  return out;
}

std::string Registry::suggest(std::string_view path) const {
  std::vector<std::string> paths;
  paths.reserve(vars_.size());
  for (const Variable& v : vars_) paths.push_back(v.path());
  return closest_match(path, paths);
}

namespace {

/// Stores `value` (already range-checked) in the variable's own representation.
void store(const Variable& v, double value) {
  switch (v.type()) {
    case ScalarType::kDouble: *static_cast<double*>(v.data()) = value; break;
    case ScalarType::kInt: *static_cast<int*>(v.data()) = static_cast<int>(value); break;
    case ScalarType::kBool: *static_cast<bool*>(v.data()) = value != 0.0; break;
  }
}

}  // namespace

void Registry::write(std::string_view path, double value) {
  const Variable* found = find(path);
  if (found == nullptr) {
    const std::string hint = suggest(path);
    throw InputError("unknown variable '" + std::string(path) + "'" +
                     (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  }
  const Variable& v = *found;
  const std::string name(path);
  if (!v.writable()) {
    throw InputError("variable '" + name + "' is a " + std::string(to_string(v.kind())) +
                     " computed by its module and cannot be set");
  }
  if (running_ && v.update() == ParameterUpdate::kInitOnly) {
    throw InputError("parameter '" + name +
                     "' is read only at initialisation and cannot change during the run; "
                     "set it before the run (--set " + name + "=... or the scenario's set:)");
  }
  if (!std::isfinite(value)) {
    throw InputError("variable '" + name + "': value must be finite");
  }
  if (value < v.min() || value > v.max()) {
    throw InputError("variable '" + name + "': " + std::to_string(value) + " is outside its range [" +
                     std::to_string(v.min()) + ", " + std::to_string(v.max()) + "]" +
                     (v.unit().empty() ? "" : " " + std::string(v.unit())));
  }
  switch (v.type()) {
    case ScalarType::kDouble: break;
    case ScalarType::kInt:
      if (value != std::floor(value) || value < static_cast<double>(std::numeric_limits<int>::min()) ||
          value > static_cast<double>(std::numeric_limits<int>::max())) {
        throw InputError("variable '" + name + "' is an integer (" + std::to_string(value) + " is not)");
      }
      break;
    case ScalarType::kBool:
      if (value != 0.0 && value != 1.0) {
        throw InputError("variable '" + name + "' is a boolean (0 or 1, true or false)");
      }
      break;
  }
  const double previous = v.read();
  store(v, value);
  if (running_ && v.update() == ParameterUpdate::kReconfigure && v.on_written() != nullptr) {
    try {
      v.on_written()(v.owner(), name);
    } catch (...) {
      store(v, previous);  // the module refused the value: keep what it runs with
      throw;
    }
  }
}

namespace detail {

std::string RegistryVisitor::join(std::string_view name) const {
  std::string out;
  for (const auto& p : prefix_) {
    if (p.empty()) continue;
    if (!out.empty() && p.front() != '[') out += '.';
    out += p;
  }
  if (!name.empty()) {
    if (!out.empty() && name.front() != '[') out += '.';
    out += name;
  }
  return out;
}

void RegistryVisitor::scalar(std::string_view name, ScalarType type, void* data,
                             std::string_view unit) {
  reg_.add(join(name), type, kind_, unit, description_, writable_, data);
}

void RegistryVisitor::push(std::string_view name) { prefix_.emplace_back(name); }
void RegistryVisitor::pop() { prefix_.pop_back(); }

}  // namespace detail
}  // namespace canyon::runtime
