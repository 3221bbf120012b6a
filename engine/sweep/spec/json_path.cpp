#include "sweep/spec/json_path.h"

namespace platoon {

namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string cur;
  for (const char c : path) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

void collect_paths(const nlohmann::json& j, const std::string& prefix,
                   std::vector<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = prefix.empty() ? it.key() : prefix + "." + it.key();
    out.push_back(p);
    if (it->is_object()) collect_paths(*it, p, out);
  }
}

void collect_leaves(const nlohmann::json& j, const std::string& prefix, nlohmann::json& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string p = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object())
      collect_leaves(*it, p, out);
    else
      out[p] = *it;
  }
}

}  // namespace

const nlohmann::json* find_path(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json* cur = &j;
  for (const auto& part : split_path(path)) {
    if (!cur->is_object()) return nullptr;
    const auto it = cur->find(part);
    if (it == cur->end()) return nullptr;
    cur = &*it;
  }
  return cur;
}

void set_path(nlohmann::json& j, const std::string& path, nlohmann::json value) {
  nlohmann::json* cur = &j;
  for (const auto& part : split_path(path)) {
    if (!cur->is_object()) *cur = nlohmann::json::object();
    cur = &(*cur)[part];
  }
  *cur = std::move(value);
}

bool paths_overlap(const std::string& a, const std::string& b) {
  const auto prefix = [](const std::string& p, const std::string& q) {
    return q.size() > p.size() && q.compare(0, p.size(), p) == 0 && q[p.size()] == '.';
  };
  return a == b || prefix(a, b) || prefix(b, a);
}

std::vector<std::string> all_paths(const nlohmann::json& j) {
  std::vector<std::string> out;
  if (j.is_object()) collect_paths(j, "", out);
  return out;
}

nlohmann::json flatten_leaves(const nlohmann::json& j) {
  nlohmann::json out = nlohmann::json::object();
  if (j.is_object()) collect_leaves(j, "", out);
  return out;
}

}  // namespace platoon
