#pragma once
// Registry<T>: named entries of one kind (environments, controller types,
// fitness functions, selection schemes), the one way evorof finds a thing by
// the name an experiment file gives.
//
// Every registry behaves the same: a name is registered once (a second
// Register of it is a bug and throws std::logic_error), Names() lists the
// names sorted, and an unknown name is one evorof::Error naming the place,
// the kind and every registered name, sorted:
//   "x.toml: environment.type: unknown environment 'xxor' (did you mean `xor`?); known:
//   pole_single, xor"
// The registration order changes nothing: lookups are by name and listings sorted.

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "evorof/common/error.h"

namespace evorof {

template <class T>
class Registry {
 public:
  /// `kind` names what is registered in messages ("environment", "controller type").
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  /// Adds `entry` as `name`; throws std::logic_error when `name` is registered already.
  void Register(const std::string& name, T entry) {
    if (Find(name)) throw std::logic_error(kind_ + " '" + name + "' registered twice");
    entries_.emplace_back(name, std::move(entry));
  }
  bool Has(const std::string& name) const { return Find(name) != nullptr; }
  /// Every registered name, sorted.
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    names.reserve(entries_.size());
    for (const auto& entry : entries_) names.push_back(entry.first);
    std::sort(names.begin(), names.end());
    return names;
  }
  /// The entry called `name`, or null.
  const T* Find(const std::string& name) const {
    for (const auto& entry : entries_)
      if (entry.first == name) return &entry.second;
    return nullptr;
  }
  /// The entry called `name`; throws UnknownError(name, where, also) when there is none.
  const T& Get(const std::string& name, const SourceLocation& where,
               const std::vector<std::string>& also = {}) const {
    if (const T* entry = Find(name)) return *entry;
    throw UnknownError(name, where, also);
  }
  /// "unknown KIND 'NAME' (did you mean ...); known: A, B, C" at `where`: the registered
  /// names and `also` (names the caller handles itself, e.g. "external"), sorted.
  Error UnknownError(const std::string& name, const SourceLocation& where,
                     const std::vector<std::string>& also = {}) const {
    std::vector<std::string> known = Names();
    known.insert(known.end(), also.begin(), also.end());
    std::sort(known.begin(), known.end());
    std::string message = "unknown ";
    message.append(kind_).append(" '").append(name).append("'").append(DidYouMean(name, known));
    message.append("; known: ");
    for (std::size_t i = 0; i < known.size(); ++i) message.append(i ? ", " : "").append(known[i]);
    return Error(where, message);
  }
  /// The entries in registration order, for code that visits every one.
  const std::vector<std::pair<std::string, T>>& entries() const { return entries_; }

 private:
  std::string kind_;
  std::vector<std::pair<std::string, T>> entries_;
};

}  // namespace evorof
